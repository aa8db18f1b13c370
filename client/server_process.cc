#include "client/server_process.h"

#include <fcntl.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"

namespace roboemu::client {

absl::StatusOr<std::unique_ptr<ServerProcess>> ServerProcess::Start(
    const Options& options) {
  std::unique_ptr<ServerProcess> process(new ServerProcess());
  absl::Status status = process->Launch(options);
  if (!status.ok()) return status;
  return process;
}

absl::Status ServerProcess::Launch(const Options& options) {
  // A fresh name per start: a restarted server must not be taken for up
  // because of its predecessor's port file.
  const std::string port_file =
      absl::StrCat(options.scratch_dir, "/port.", getpid(), ".",
                   absl::GetCurrentTimeNanos());
  std::vector<std::string> args = {options.binary, "--listen=127.0.0.1:0",
                                   absl::StrCat("--port_file=", port_file)};
  args.insert(args.end(), options.flags.begin(), options.flags.end());
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  int log_fd = -1;
  if (!options.stderr_path.empty()) {
    log_fd = open(options.stderr_path.c_str(),
                  O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0) {
      return absl::InternalError(absl::StrCat(
          "cannot create ", options.stderr_path, ": ", std::strerror(errno)));
    }
  }
  pid_ = fork();
  if (pid_ < 0) {
    if (log_fd >= 0) close(log_fd);
    return absl::InternalError(absl::StrCat("fork: ", std::strerror(errno)));
  }
  if (pid_ == 0) {
    // Only async-signal-safe calls between fork and exec.
    if (options.die_with_parent) prctl(PR_SET_PDEATHSIG, SIGTERM);
    // The child must not inherit a blocked SIGTERM (tests block it).
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    if (log_fd >= 0) dup2(log_fd, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  if (log_fd >= 0) close(log_fd);
  const absl::Time deadline = absl::Now() + options.timeout;
  while (true) {
    std::ifstream in(port_file);
    if (in >> port_ && port_ > 0) break;
    port_ = 0;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return absl::UnavailableError(absl::StrCat(
          options.binary, " exited before serving, status ", status));
    }
    if (absl::Now() > deadline) {
      return absl::UnavailableError(
          absl::StrCat(options.binary, " wrote no port file"));
    }
    absl::SleepFor(absl::Milliseconds(20));
  }
  channel_ = grpc::CreateChannel(address(), grpc::InsecureChannelCredentials());
  if (!channel_->WaitForConnected(absl::ToChronoTime(deadline))) {
    return absl::UnavailableError(
        absl::StrCat(options.binary, " not connectable on port ", port_));
  }
  return absl::OkStatus();
}

ServerProcess::~ServerProcess() { Kill(); }

std::string ServerProcess::address() const {
  return absl::StrCat("127.0.0.1:", port_);
}

void ServerProcess::Kill() {
  if (pid_ <= 0) return;
  kill(pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
}

absl::StatusOr<int> ServerProcess::WaitForExit(absl::Duration timeout) {
  const absl::Time deadline = absl::Now() + timeout;
  while (true) {
    int status = 0;
    const pid_t done = waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      pid_ = -1;
      if (WIFEXITED(status)) return WEXITSTATUS(status);
      if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
      return -1;
    }
    if (done < 0) return absl::InternalError(std::strerror(errno));
    if (absl::Now() > deadline) {
      Kill();
      return absl::DeadlineExceededError("server did not exit in time");
    }
    absl::SleepFor(absl::Milliseconds(20));
  }
}

absl::StatusOr<int> ServerProcess::Terminate(absl::Duration timeout) {
  if (pid_ <= 0) return absl::FailedPreconditionError("not running");
  channel_.reset();
  kill(pid_, SIGTERM);
  return WaitForExit(timeout);
}

}  // namespace roboemu::client

#include "tests/testing/server_process.h"

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"

namespace roboemu::testing {

absl::StatusOr<std::unique_ptr<ServerProcess>> ServerProcess::Start(
    const std::string& binary, const std::string& db_path,
    const std::string& scratch_dir, const std::vector<std::string>& extra_flags,
    absl::Duration timeout) {
  static_assert(sizeof(pid_t) <= sizeof(int64_t));
  const std::string port_file =
      absl::StrCat(scratch_dir, "/port.", absl::GetCurrentTimeNanos());
  std::vector<std::string> args = {binary, "--listen=127.0.0.1:0",
                                   absl::StrCat("--port_file=", port_file),
                                   absl::StrCat("--db=", db_path)};
  args.insert(args.end(), extra_flags.begin(), extra_flags.end());
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);

  std::unique_ptr<ServerProcess> process(new ServerProcess());
  process->pid_ = fork();
  if (process->pid_ < 0) {
    return absl::InternalError(absl::StrCat("fork: ", std::strerror(errno)));
  }
  if (process->pid_ == 0) {
    // The child must not inherit a blocked SIGTERM from the test.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  const absl::Time deadline = absl::Now() + timeout;
  while (true) {
    std::ifstream in(port_file);
    if (in >> process->port_ && process->port_ > 0) break;
    int status = 0;
    if (waitpid(process->pid_, &status, WNOHANG) == process->pid_) {
      process->pid_ = -1;
      return absl::UnavailableError(
          absl::StrCat(binary, " exited before serving, status ", status));
    }
    if (absl::Now() > deadline) {
      return absl::UnavailableError(
          absl::StrCat(binary, " wrote no port file"));
    }
    absl::SleepFor(absl::Milliseconds(20));
  }
  process->channel_ =
      grpc::CreateChannel(absl::StrCat("127.0.0.1:", process->port_),
                          grpc::InsecureChannelCredentials());
  if (!process->channel_->WaitForConnected(absl::ToChronoTime(deadline))) {
    return absl::UnavailableError(
        absl::StrCat(binary, " not connectable on port ", process->port_));
  }
  return process;
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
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

}  // namespace roboemu::testing

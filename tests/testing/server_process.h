// Runs the real roboemu-server binary as a child process, for integration
// tests (the RunServer / WaitForServerReady pattern of TF Serving's tests).
#ifndef ROBOEMU_TESTS_TESTING_SERVER_PROCESS_H_
#define ROBOEMU_TESTS_TESTING_SERVER_PROCESS_H_

#include <grpcpp/channel.h>
#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace roboemu::testing {

// One child process. Not thread-safe. The destructor kills a child still
// running (SIGKILL) and reaps it.
class ServerProcess {
 public:
  // Starts `binary --listen=127.0.0.1:0 --port_file=<dir>/port.N --db=<db>`
  // plus `extra_flags`, waits for the port file and for the channel to
  // connect. Unavailable if it doesn't come up within `timeout`.
  static absl::StatusOr<std::unique_ptr<ServerProcess>> Start(
      const std::string& binary, const std::string& db_path,
      const std::string& scratch_dir,
      const std::vector<std::string>& extra_flags,
      absl::Duration timeout = absl::Seconds(30));

  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::shared_ptr<grpc::Channel> channel() const { return channel_; }

  // Sends SIGTERM and waits for the exit; returns the exit code (128 +
  // signal if killed by one). DeadlineExceeded if it doesn't exit within
  // `timeout` (it is then killed).
  absl::StatusOr<int> Terminate(absl::Duration timeout = absl::Seconds(30));

 private:
  ServerProcess() = default;
  absl::StatusOr<int> WaitForExit(absl::Duration timeout);

  pid_t pid_ = -1;
  int port_ = 0;
  std::shared_ptr<grpc::Channel> channel_;
};

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_SERVER_PROCESS_H_

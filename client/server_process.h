// Runs a roboemu-server binary as a child process on a free loopback port:
// the embedded server of `reproduce` and `sweep`, and the real server of
// the integration tests.
#ifndef ROBOEMU_CLIENT_SERVER_PROCESS_H_
#define ROBOEMU_CLIENT_SERVER_PROCESS_H_

#include <grpcpp/channel.h>
#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace roboemu::client {

// One child process. Not thread-safe. The destructor kills a child still
// running (SIGKILL) and reaps it; call Terminate() for a clean stop.
class ServerProcess {
 public:
  struct Options {
    // Path of the roboemu-server binary.
    std::string binary;
    // Flags after --listen=127.0.0.1:0 and --port_file (e.g. --db=PATH).
    std::vector<std::string> flags;
    // Where the port file is written (a fresh name each start).
    std::string scratch_dir;
    // How long the server may take to write its port and accept a
    // connection.
    absl::Duration timeout = absl::Seconds(30);
    // The child gets SIGTERM when this process dies (even by SIGKILL), so
    // an embedded server never trains on alone.
    bool die_with_parent = false;
    // The child's stderr goes to this file; empty: inherited.
    std::string stderr_path;
  };

  // Starts the child, waits for its port file and for a channel to it to
  // connect. Unavailable if it exits first or does not come up within
  // options.timeout; Internal if it cannot be forked.
  static absl::StatusOr<std::unique_ptr<ServerProcess>> Start(
      const Options& options);

  virtual ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  // "127.0.0.1:PORT".
  std::string address() const;
  // The child's pid; -1 once it has been reaped.
  pid_t pid() const { return pid_; }
  // An insecure channel to the server, connected by Start().
  std::shared_ptr<grpc::Channel> channel() const { return channel_; }

  // Drops the channel, sends SIGTERM and waits for the exit; returns the
  // exit code (128 + signal if killed by one). DeadlineExceeded if it does
  // not exit within `timeout`: it is then killed. FailedPrecondition if it
  // is not running.
  absl::StatusOr<int> Terminate(absl::Duration timeout = absl::Seconds(30));

  // Sends SIGKILL (no shutdown path runs) and reaps the child; a no-op if
  // it is not running.
  void Kill();

 protected:
  ServerProcess() = default;
  // Starts the child as Start() does, into this object.
  absl::Status Launch(const Options& options);

 private:
  absl::StatusOr<int> WaitForExit(absl::Duration timeout);

  pid_t pid_ = -1;
  int port_ = 0;
  std::shared_ptr<grpc::Channel> channel_;
};

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_SERVER_PROCESS_H_

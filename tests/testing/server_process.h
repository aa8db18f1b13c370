// The real roboemu-server binary as a child process, for integration tests
// (the RunServer / WaitForServerReady pattern of TF Serving's tests): the
// client's ServerProcess with the tests' store flag.
#ifndef ROBOEMU_TESTS_TESTING_SERVER_PROCESS_H_
#define ROBOEMU_TESTS_TESTING_SERVER_PROCESS_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "client/server_process.h"

namespace roboemu::testing {

// One child process; see client::ServerProcess (Terminate, Kill, port,
// channel; the destructor kills it). Not thread-safe.
class ServerProcess : public client::ServerProcess {
 public:
  // Starts `binary --listen=127.0.0.1:0 --port_file=<scratch_dir>/port.N
  // --db=<db_path>` plus `extra_flags` with the test's stderr, waits for
  // the port file and for the channel to connect. Unavailable if it
  // doesn't come up within `timeout`.
  static absl::StatusOr<std::unique_ptr<ServerProcess>> Start(
      const std::string& binary, const std::string& db_path,
      const std::string& scratch_dir,
      const std::vector<std::string>& extra_flags,
      absl::Duration timeout = absl::Seconds(30));

 private:
  ServerProcess() = default;
};

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_SERVER_PROCESS_H_

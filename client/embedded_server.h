// The roboemu-server that `reproduce` and `sweep` start when no --server
// is given.
#ifndef ROBOEMU_CLIENT_EMBEDDED_SERVER_H_
#define ROBOEMU_CLIENT_EMBEDDED_SERVER_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "client/server_process.h"

namespace roboemu::client {

// A roboemu-server child process (see ServerProcess) on a free loopback
// port with its SQLite store and log in a fresh temporary directory; it
// dies with this process. The destructor stops it (SIGTERM, then SIGKILL
// after 30 s) and removes the directory. Not thread-safe.
class EmbeddedServer {
 public:
  // `binary` empty: roboemu-server beside this executable, or in
  // ../server/ (the build tree's layout); FailedPrecondition naming
  // --server-binary if there is none. `threads`: its compute threads.
  static absl::StatusOr<std::unique_ptr<EmbeddedServer>> Start(
      const std::string& binary, int threads);
  ~EmbeddedServer();
  EmbeddedServer(const EmbeddedServer&) = delete;
  EmbeddedServer& operator=(const EmbeddedServer&) = delete;

  // "127.0.0.1:PORT".
  std::string address() const { return process_->address(); }

 private:
  EmbeddedServer() = default;

  // Declared first so that the process stops before the directory goes.
  std::string dir_;
  std::unique_ptr<ServerProcess> process_;
};

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_EMBEDDED_SERVER_H_

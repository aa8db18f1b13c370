// The server-backed subcommands' connection: flags shared by all of them, a
// channel that fails clearly when the server is unreachable, deadlines on
// unary calls, and the mapping of gRPC errors to exit codes and messages.
#ifndef ROBOEMU_CLIENT_CONNECTION_H_
#define ROBOEMU_CLIENT_CONNECTION_H_

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "google/protobuf/message.h"

namespace roboemu::client {

// Flags every server-backed subcommand takes.
struct RemoteFlags {
  std::string server = "127.0.0.1:50051";  // --server ADDR
  bool json = false;                       // --json: machine-readable output
  double timeout_seconds = 30;             // --timeout: unary RPC deadline
  double connect_seconds = 5;              // how long to wait for the server
  // --tls-ca FILE: speak TLS, trusting the PEM CA certificates in FILE.
  std::string tls_ca;
  // --tls-server-name NAME: the name the server's certificate must carry,
  // when it differs from the host of --server (e.g. a probe on 127.0.0.1).
  std::string tls_server_name;
  // --token-file FILE: send "authorization: Bearer <token>" on every call;
  // empty takes the token from env ROBOEMU_TOKEN, if set. Needs --tls-ca.
  std::string token_file;
};

// Registers --server, --json, --timeout, --tls-ca, --tls-server-name and
// --token-file on `app`, bound to `flags`.
void AddRemoteFlags(CLI::App* app, RemoteFlags* flags);

// Returns a connected channel to flags.server (TLS with flags.tls_ca, the
// bearer token as call credentials), or Unavailable "cannot reach server at
// ADDR" after flags.connect_seconds; InvalidArgument for an unreadable
// --tls-ca / --token-file or a token without TLS.
absl::StatusOr<std::shared_ptr<grpc::Channel>> Connect(
    const RemoteFlags& flags);

// Sets the unary deadline of `context` from flags.timeout_seconds.
void SetDeadline(const RemoteFlags& flags, grpc::ClientContext* context);

// Converts a gRPC status (code and message kept).
absl::Status FromGrpc(const grpc::Status& status);

// "NOT_FOUND", "UNAVAILABLE", ...
std::string StatusCodeName(absl::StatusCode code);

// Returns `message` as JSON (proto3 JSON mapping, field names as in the
// proto, one line, enums by name).
std::string ToJson(const google::protobuf::Message& message);

// A failed command's exit status: 2 for a usage error (the client's own
// argument checks), 1 for an error of the server or the connection.
struct CommandError {
  absl::Status status;
  bool usage = false;
};

// Usage errors: bad flag values found by the client before any RPC.
inline CommandError UsageError(absl::Status status) {
  return {std::move(status), true};
}
inline CommandError ServerError(absl::Status status) {
  return {std::move(status), false};
}

// Prints "roboemu: CODE: message" to stderr and returns 2 or 1.
int ReportError(const CommandError& error);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_CONNECTION_H_

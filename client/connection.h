// The server-backed subcommands' connection: flags shared by all of them, a
// channel that fails clearly when the server is unreachable, and deadlines
// on unary calls.
#ifndef ROBOEMU_CLIENT_CONNECTION_H_
#define ROBOEMU_CLIENT_CONNECTION_H_

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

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

// Adds the subcommand `name` to `parent` with the remote flags bound to
// `flags`; returns it (owned by `parent`).
CLI::App* AddRemoteCommand(CLI::App* parent, const std::string& name,
                           const std::string& help, RemoteFlags* flags);

// Flag storage of the subcommands that take one job or model id; must
// outlive parsing and running.
struct IdCommandOptions {
  RemoteFlags flags;
  std::string id;               // the positional argument
  CLI::App* command = nullptr;  // set by AddIdCommand
};

// Adds the subcommand `name ID` (`id_help` describes ID) with the remote
// flags to `parent`, bound to `options`.
void AddIdCommand(CLI::App* parent, const std::string& name,
                  const std::string& help, const std::string& id_help,
                  IdCommandOptions* options);

// Returns a connected channel to flags.server (TLS with flags.tls_ca, the
// bearer token as call credentials), or Unavailable "cannot reach server at
// ADDR" after flags.connect_seconds; InvalidArgument for an unreadable
// --tls-ca / --token-file or a token without TLS.
absl::StatusOr<std::shared_ptr<grpc::Channel>> Connect(
    const RemoteFlags& flags);

// Sets the unary deadline of `context` from flags.timeout_seconds.
void SetDeadline(const RemoteFlags& flags, grpc::ClientContext* context);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_CONNECTION_H_

// How a failed command ends: the exit status (2 for a usage error, 1 for an
// error of the server or the connection), the message on stderr and, with
// --json, an error object on stdout.
#ifndef ROBOEMU_CLIENT_COMMAND_ERROR_H_
#define ROBOEMU_CLIENT_COMMAND_ERROR_H_

#include <string>
#include <utility>

#include "absl/status/status.h"

namespace roboemu::client {

// A failed command's status and whether the client's own argument checks
// found it (usage) or the server / the connection did.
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

// "NOT_FOUND", "UNAVAILABLE", ... (the names gRPC uses).
std::string StatusCodeName(absl::StatusCode code);

// {"error":{"code":"NOT_FOUND","message":"..."}}: what --json prints on
// stdout for a failed command.
std::string ErrorJson(const absl::Status& status);

// Prints "roboemu: CODE: message" to stderr and, with `json`, ErrorJson to
// stdout; returns 2 (usage) or 1.
int ReportError(const CommandError& error, bool json);

// ReportError(UsageError(status), json) and ReportError(ServerError(status),
// json).
int FailUsage(bool json, absl::Status status);
int FailServer(bool json, absl::Status status);

// The offline subcommands' exit status for `status`: 0 OK, 2 bad input or
// usage (InvalidArgument, NotFound, OutOfRange), 1 otherwise.
int ExitCode(const absl::Status& status);

// The offline subcommands' errors: "roboemu: message" on stderr (and with
// `json` ErrorJson on stdout); returns ExitCode(status).
int FailOffline(bool json, const absl::Status& status);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_COMMAND_ERROR_H_

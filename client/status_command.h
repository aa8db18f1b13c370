// `roboemu status`: the server's version, uptime, load and store size.
#ifndef ROBOEMU_CLIENT_STATUS_COMMAND_H_
#define ROBOEMU_CLIENT_STATUS_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>

#include "client/connection.h"
#include "roboemu/v1/trainer.pb.h"

namespace roboemu::client {

// Flag storage of `roboemu status`; must outlive parsing and running.
struct StatusOptions {
  RemoteFlags flags;
  CLI::App* command = nullptr;  // set by AddStatusCommand
};

// Registers `status` on `app`, bound to `options`.
void AddStatusCommand(CLI::App* app, StatusOptions* options);

// Prints FormatServerStatus (the response with --json). Returns 0, or 1 for
// an error of the server or the connection.
int RunStatusCommand(const StatusOptions& options);

// The human-readable text: one "label  value" line each for version,
// uptime, pool, jobs, speed and store. Exposed for tests.
std::string FormatServerStatus(const v1::ServerStatusResponse& status);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_STATUS_COMMAND_H_

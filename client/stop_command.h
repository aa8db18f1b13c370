// `roboemu stop ID`: stops a job (a no-op for a finished one).
#ifndef ROBOEMU_CLIENT_STOP_COMMAND_H_
#define ROBOEMU_CLIENT_STOP_COMMAND_H_

#include <CLI/CLI.hpp>

#include "client/connection.h"

namespace roboemu::client {

using StopOptions = IdCommandOptions;

// Registers `stop ID` on `app`, bound to `options`.
void AddStopCommand(CLI::App* app, StopOptions* options);

// Stops the job and prints its summary (the job as JSON with --json).
// Returns 0, or 1 for an error of the server or the connection.
int RunStopCommand(const StopOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_STOP_COMMAND_H_

// The subcommands that name one job by its id, each in its own
// <name>_command.cc. They share IdCommandOptions: the remote flags and the
// positional id. Every Run... returns 0, or 1 for an error of the server
// (NOT_FOUND for an unknown id) or of the connection, printed as
// {"error":...} with --json.
#ifndef ROBOEMU_CLIENT_ID_COMMANDS_H_
#define ROBOEMU_CLIENT_ID_COMMANDS_H_

#include <CLI/CLI.hpp>

#include "client/connection.h"

namespace roboemu::client {

// `roboemu job ID`: shows a job: its state, errors and model (JSON with
// --json).
void AddJobCommand(CLI::App* app, IdCommandOptions* options);
int RunJobCommand(const IdCommandOptions& options);

// `roboemu stop ID`: stops a job (a no-op for a finished one) and prints its
// summary (the job as JSON with --json).
void AddStopCommand(CLI::App* app, IdCommandOptions* options);
int RunStopCommand(const IdCommandOptions& options);

// `roboemu resume ID`: requeues an INTERRUPTED job from its last checkpoint
// and prints its summary (the job as JSON with --json). FAILED_PRECONDITION
// if the job is not INTERRUPTED or has no checkpoint.
void AddResumeCommand(CLI::App* app, IdCommandOptions* options);
int RunResumeCommand(const IdCommandOptions& options);

// `roboemu watch ID`: follows a job's error curve until it ends (see
// WatchPrinter): live on a terminal, else progress lines; with --json every
// curve point as it arrives and then the final job, one JSON object a line.
void AddWatchCommand(CLI::App* app, IdCommandOptions* options);
int RunWatchCommand(const IdCommandOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_ID_COMMANDS_H_

// `roboemu watch ID`: follows a job's error curve until it ends: live on a
// terminal, progress lines otherwise.
#ifndef ROBOEMU_CLIENT_WATCH_COMMAND_H_
#define ROBOEMU_CLIENT_WATCH_COMMAND_H_

#include <CLI/CLI.hpp>

#include "client/connection.h"

namespace roboemu::client {

using WatchOptions = IdCommandOptions;

// Registers `watch ID` on `app`, bound to `options`.
void AddWatchCommand(CLI::App* app, WatchOptions* options);

// Follows the job (see WatchPrinter): live on a terminal, else progress
// lines; with --json every curve point as it arrives and then the final
// job, one JSON object a line. Returns 0, or 1 for an error of the server
// (NOT_FOUND for an unknown id) or the connection.
int RunWatchCommand(const WatchOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_WATCH_COMMAND_H_

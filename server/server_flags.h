// The command line of roboemu-server. Flags are dash-separated
// (--max-running-jobs), as the CLI's are; the underscore spellings of
// earlier releases (--max_running_jobs) are still accepted for one release,
// each use logging a deprecation line.
#ifndef ROBOEMU_SERVER_SERVER_FLAGS_H_
#define ROBOEMU_SERVER_SERVER_FLAGS_H_

#include <CLI/CLI.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "server/server.h"

namespace roboemu::server {

// What the flags set: the server's options and what main itself does.
struct ServerFlags {
  // Server::Start's options; the pool's threads default to the machine's
  // hardware threads.
  Server::Options options = DefaultServerOptions();
  // Where to write the bound port once serving (empty: nowhere).
  std::string port_file;
  // Grace period of open calls at shutdown, seconds.
  double shutdown_seconds = 10.0;
  // The bearer token's file (empty: env ROBOEMU_TOKEN).
  std::string token_file;

  // Server::Options with pool_threads = the hardware threads (at least 1).
  static Server::Options DefaultServerOptions();
};

// Registers every flag of roboemu-server on `app`, writing into `flags`
// (not owned; must outlive the parse).
// The queue's flags (--replica-id, --lease-seconds, --heartbeat-seconds,
// --queue-poll-seconds) into `manager`; AddServerFlags adds them.
void AddQueueFlags(CLI::App* app, JobManager::Options* manager);

void AddServerFlags(CLI::App* app, ServerFlags* flags);

// Returns `args` (argv, the program name first) with every flag of `app`
// that is spelled with underscores (--port_file, --port_file=F) spelled
// with dashes, and writes one line per such use to `log`:
//   roboemu-server: --port_file is deprecated, use --port-file
// Arguments after a lone "--" are left alone.
std::vector<std::string> RenameDeprecatedFlags(
    const CLI::App& app, const std::vector<std::string>& args,
    std::ostream& log);

// Parses `args` (argv, the program name first) into the flags registered
// on `app`, after RenameDeprecatedFlags (its lines go to `log`). Returns
// nothing when parsed; otherwise the exit code of --help (0) or of a
// usage error, whose message CLI11 has printed.
std::optional<int> ParseServerFlags(CLI::App* app,
                                    const std::vector<std::string>& args,
                                    std::ostream& log);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_SERVER_FLAGS_H_

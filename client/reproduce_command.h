// `roboemu reproduce`: the seed's Figure 4.1 and Table 4.1 trained through
// the server (a running one with --server, else an embedded one), the
// seed's 10-pattern test protocol beside a 5,000-pattern one, where the
// error sits, and with --best the tuned recipes against the bars;
// written as a report folder (report.md, SVG, CSV).
#ifndef ROBOEMU_CLIENT_REPRODUCE_COMMAND_H_
#define ROBOEMU_CLIENT_REPRODUCE_COMMAND_H_

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "client/connection.h"

namespace roboemu::client {

// Flag storage; 0 for a number means "the mode's default" (full or
// --quick), resolved by ResolveReproduceDefaults.
struct ReproduceOptions {
  RemoteFlags flags;
  std::string server_binary;  // --server-binary, for the embedded server
  int server_threads = 2;     // --server-threads
  std::string out = "roboemu-results";
  bool quick = false;
  bool best = false;
  int seeds = 0;              // Figure 4.1 seeds (default 5, quick 2)
  int64_t figure_cycles = 0;  // default 10,000, quick 2,000
  int64_t table_cycles = 0;   // Table 4.1 max_cycles; 0: the presets'
  double table_seconds = 0;   // per Table 4.1 job: 180, quick 6
  double best_seconds = 0;    // per --best job: 540, quick 8
  int test_patterns = 0;      // 5,000, quick 1,000
  int draws = 0;              // 10-pattern draws: 1,000, quick 200
  uint64_t seed = 1;          // first job seed
  // --controllers: only the controller comparison (controllers.md).
  bool controllers = false;
  double controller_seconds = 0;  // per controller job: 600, quick 10
  int controller_scenes = 0;      // evaluation scenes: 1,000, quick 200

  CLI::App* command = nullptr;
  CLI::Option* server_option = nullptr;
};

void AddReproduceCommand(CLI::App* app, ReproduceOptions* options);

// Fills the zero fields with the mode's defaults.
void ResolveReproduceDefaults(ReproduceOptions* options);

// Runs the command; returns the exit status (0, 1 server or I/O error).
int RunReproduceCommand(ReproduceOptions options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_REPRODUCE_COMMAND_H_

// `roboemu sweep`: a grid of training jobs (hidden sizes x set sizes x
// algorithms x layers x encodings) submitted to the server (a running one
// with --server, else an embedded one), watched, and tabulated as accuracy
// against size against time: sweep.md, sweep.csv and sweep.svg (test
// rms_pct vs training seconds, one marker per job).
#ifndef ROBOEMU_CLIENT_SWEEP_COMMAND_H_
#define ROBOEMU_CLIENT_SWEEP_COMMAND_H_

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "client/connection.h"
#include "client/job_runner.h"

namespace roboemu::client {

struct SweepOptions {
  RemoteFlags flags;
  std::string server_binary;
  int server_threads = 2;
  std::string out = "roboemu-sweep";
  std::string emulator;  // --emulator (a standard emulator)
  std::string preset;    // --preset: the options every grid point overrides
  // Axes; an empty axis keeps the preset's (or trainer's) value.
  std::vector<int> hidden;
  std::vector<int> patterns;
  std::vector<std::string> algorithms;
  std::vector<int> layers;
  std::vector<std::string> encodings;
  double max_seconds = 60;
  int64_t max_cycles = 0;  // 0: the preset's
  int test_patterns = 1000;
  uint64_t seed = 1;

  CLI::App* command = nullptr;
  CLI::Option* server_option = nullptr;
};

void AddSweepCommand(CLI::App* app, SweepOptions* options);

// The grid's jobs, in row-major order of the axes (hidden outermost, then
// patterns, algorithms, layers, encodings). Labels and the report's
// encoding column use the canonical encoding names. InvalidArgument naming
// the flag for an unknown algorithm or encoding, or no --emulator / --preset.
absl::StatusOr<std::vector<JobSpec>> BuildSweepJobs(
    const SweepOptions& options);

// Returns the exit status: 0, 2 usage error, 1 server or I/O error.
int RunSweepCommand(const SweepOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_SWEEP_COMMAND_H_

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
absl::StatusOr<std::vector<JobSpec>> BuildSweepJobs(const SweepOptions& options);

// The tokens of an --encodings item, in canonical order: per_sensor,
// cos_sin, relative, straight_flag, wall_flags, obstacle_flags
// (v1::EmulatorEncoding's form = PER_SENSOR and the fields of those names;
// relative = relative_obstacles, cos_sin = heading_cos_sin).
std::vector<std::string> SweepEncodingTokens();

// One --encodings item: "seed" (the seed's encoding) or a '+'-joined set of
// tokens, in any order, e.g. "per_sensor+cos_sin+relative". Every field of
// the result is set (false included), so the grid point's encoding is
// exactly the named one whatever the preset's. InvalidArgument
// "--encodings: ..." naming an unknown, empty or repeated token and the
// allowed ones.
absl::StatusOr<v1::EmulatorEncoding> ParseSweepEncoding(absl::string_view item);

// The canonical name of an encoding: its set tokens in the order of
// SweepEncodingTokens() joined by '+', or "seed" when none is set.
std::string SweepEncodingName(const v1::EmulatorEncoding& encoding);

// Returns the exit status: 0, 2 usage error, 1 server or I/O error.
int RunSweep(const SweepOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_SWEEP_COMMAND_H_

// `roboemu simulate sensors|dynamics`: the analytical models over a CSV of
// inputs (docs/model.md §4, §5).
#ifndef ROBOEMU_CLIENT_SIMULATE_COMMAND_H_
#define ROBOEMU_CLIENT_SIMULATE_COMMAND_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "client/model_flags.h"

namespace roboemu::client {

struct SimulateOptions {
  // Model parameters (resolved: see ResolveModelFlags).
  ModelFlags model;
  // Sensors: environment name, "straight" or "l_shape".
  std::string env = "straight";
  // Sensors: obstructing vehicles per row.
  int obstacles = 0;
  // Input CSV path, "-" for stdin.
  std::string input = "-";
  // Output CSV path, "-" for stdout.
  std::string output = "-";
};

// Returns the header the sensors input must have: x,y,theta,ox1,oy1,...
std::vector<std::string> SensorsInputHeader(int obstacles);

// Returns the output CSV (header r0..r{n-1}) for the input CSV text.
// InvalidArgument names the line and column of the first bad value.
absl::StatusOr<std::string> SimulateSensors(const SimulateOptions& options,
                                            absl::string_view input_csv);

// Input header go,turn,angle; output forward,left,dtheta.
absl::StatusOr<std::string> SimulateDynamics(const SimulateOptions& options,
                                             absl::string_view input_csv);

// Reads the whole of `path` ("-" = stdin). NotFound if it cannot be opened.
absl::StatusOr<std::string> ReadInput(const std::string& path);
// Writes `contents` to `path` ("-" = stdout) at once: a file is written to
// a temporary beside it and renamed, so it is never half-written.
absl::Status WriteOutput(const std::string& path, absl::string_view contents);

// Reads options.input, simulates, writes options.output only on success.
absl::Status RunSimulateSensors(const SimulateOptions& options);
absl::Status RunSimulateDynamics(const SimulateOptions& options);

// Maps a status to the process exit code: 0 OK, 2 bad input or usage
// (InvalidArgument, NotFound, OutOfRange), 1 otherwise.
int ExitCode(const absl::Status& status);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_SIMULATE_COMMAND_H_

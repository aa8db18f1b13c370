// `roboemu simulate sensors|dynamics`: the analytical models over a CSV of
// inputs (docs/model.md §4, §5).
#ifndef ROBOEMU_CLIENT_SIMULATE_COMMAND_H_
#define ROBOEMU_CLIENT_SIMULATE_COMMAND_H_

#include <CLI/CLI.hpp>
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

// Reads options.input, simulates, writes options.output only on success.
absl::Status RunSimulateSensors(const SimulateOptions& options);
absl::Status RunSimulateDynamics(const SimulateOptions& options);

// Flag storage of `roboemu simulate sensors|dynamics`; must outlive parsing
// and running.
struct SimulateCommandOptions {
  SimulateOptions simulate;
  CLI::App* command = nullptr;  // set by AddSimulateCommand
  CLI::App* sensors = nullptr;  // its two subcommands
  CLI::App* dynamics = nullptr;
};

// Registers `simulate sensors` and `simulate dynamics` and their flags on
// `app`, bound to `options`.
void AddSimulateCommand(CLI::App* app, SimulateCommandOptions* options);

// Resolves the model flags and runs the parsed subcommand. Returns
// ExitCode of the outcome (the error printed as "roboemu: message").
int RunSimulateCommand(const SimulateCommandOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_SIMULATE_COMMAND_H_

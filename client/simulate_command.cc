#include "client/simulate_command.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/command_error.h"
#include "client/csv.h"
#include "client/file_io.h"
#include "core/base/status_macros.h"
#include "core/world/dynamics.h"
#include "core/world/environment.h"
#include "core/world/sensors.h"

namespace roboemu::client {

std::vector<std::string> SensorsInputHeader(int obstacles) {
  std::vector<std::string> header = {"x", "y", "theta"};
  for (int k = 1; k <= obstacles; ++k) {
    header.push_back(absl::StrCat("ox", k));
    header.push_back(absl::StrCat("oy", k));
    header.push_back(absl::StrCat("otheta", k));
  }
  return header;
}

absl::StatusOr<std::string> SimulateSensors(const SimulateOptions& options,
                                            absl::string_view input_csv) {
  if (options.obstacles < 0 || options.obstacles > 1000) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "--obstacles: must be in [0, 1000], got %d", options.obstacles));
  }
  ASSIGN_OR_RETURN(Environment env,
                   NamedEnvironment(options.env, options.model.wall_thickness));
  ASSIGN_OR_RETURN(SensorModel model,
                   SensorModel::Create(options.model.vehicle, env));
  ASSIGN_OR_RETURN(
      CsvTable table,
      ParseNumericCsv(input_csv, SensorsInputHeader(options.obstacles)));
  MatrixXd readings(model.num_sensors(), table.rows.rows());
  model.ComputeReadingsBatch(table.rows.transpose(), readings);
  std::vector<std::string> header;
  for (int i = 0; i < model.num_sensors(); ++i) {
    header.push_back(absl::StrCat("r", i));
  }
  return FormatNumericCsv(header, readings.transpose());
}

absl::StatusOr<std::string> SimulateDynamics(const SimulateOptions& options,
                                             absl::string_view input_csv) {
  RETURN_IF_ERROR(ValidateDynamicsOptions(options.model.dynamics));
  ASSIGN_OR_RETURN(CsvTable table,
                   ParseNumericCsv(input_csv, {"go", "turn", "angle"}));
  MatrixXd out(table.rows.rows(), 3);
  for (Eigen::Index r = 0; r < table.rows.rows(); ++r) {
    const int line = table.line_numbers[r];
    Control c;
    c.angle = table.rows(r, 2);
    for (int col : {0, 1}) {
      const double v = table.rows(r, col);
      if (v != std::round(v)) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "line %d, column %d (%s): must be an integer, got %.17g", line,
            col + 1, col == 0 ? "go" : "turn", v));
      }
    }
    // Whole numbers of any size are range-checked by ValidateControl.
    c.go = std::abs(table.rows(r, 0)) < 10 ? static_cast<int>(table.rows(r, 0))
                                           : 10;
    c.turn = std::abs(table.rows(r, 1)) < 10
                 ? static_cast<int>(table.rows(r, 1))
                 : 10;
    const absl::Status valid = ValidateControl(options.model.dynamics, c);
    if (!valid.ok()) {
      const int col = (c.go != 0 && c.go != 1)        ? 1
                      : (c.turn != -1 && c.turn != 1) ? 2
                                                      : 3;
      return absl::InvalidArgumentError(absl::StrFormat(
          "line %d, column %d: %s", line, col, valid.message()));
    }
    const Movement m = ComputeMovement(options.model.dynamics, c);
    out.row(r) << m.forward, m.left, m.dtheta;
  }
  return FormatNumericCsv({"forward", "left", "dtheta"}, out);
}

absl::Status RunSimulateSensors(const SimulateOptions& options) {
  ASSIGN_OR_RETURN(std::string input, ReadInput(options.input));
  ASSIGN_OR_RETURN(std::string output, SimulateSensors(options, input));
  return WriteOutput(options.output, output);
}

absl::Status RunSimulateDynamics(const SimulateOptions& options) {
  ASSIGN_OR_RETURN(std::string input, ReadInput(options.input));
  ASSIGN_OR_RETURN(std::string output, SimulateDynamics(options, input));
  return WriteOutput(options.output, output);
}

void AddSimulateCommand(CLI::App* app, SimulateCommandOptions* options) {
  SimulateOptions* sim = &options->simulate;
  options->command =
      app->add_subcommand("simulate", "run the analytical models over a CSV");
  options->command->require_subcommand(1);
  options->sensors = options->command->add_subcommand(
      "sensors", "sensor readings (docs/model.md §4)");
  options->sensors->add_option("--env", sim->env, "environment")
      ->required()
      ->check(CLI::IsMember({"straight", "l_shape"}));
  options->sensors
      ->add_option("--obstacles", sim->obstacles,
                   "obstructing vehicles per row")
      ->capture_default_str();
  AddGeometryFlags(options->sensors, &sim->model);
  options->dynamics = options->command->add_subcommand(
      "dynamics", "movement vectors (docs/model.md §5)");
  AddDynamicsFlags(options->dynamics, &sim->model);
  for (CLI::App* sub : {options->sensors, options->dynamics}) {
    sub->add_option("--input,-i", sim->input, "input CSV, - for stdin")
        ->capture_default_str();
    sub->add_option("--output,-o", sim->output, "output CSV, - for stdout")
        ->capture_default_str();
  }
}

int RunSimulateCommand(const SimulateCommandOptions& options) {
  SimulateOptions sim = options.simulate;
  absl::Status status = ResolveModelFlags(&sim.model);
  if (status.ok()) {
    status = options.sensors->parsed() ? RunSimulateSensors(sim)
                                       : RunSimulateDynamics(sim);
  }
  return status.ok() ? 0 : FailOffline(/*json=*/false, status);
}

}  // namespace roboemu::client

#include "client/simulate_command.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/csv.h"
#include "core/world/dynamics.h"
#include "core/world/environment.h"
#include "core/world/sensors.h"
#include "core/base/status_macros.h"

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
  ASSIGN_OR_RETURN(CsvTable table,
                   ParseNumericCsv(input_csv,
                                   SensorsInputHeader(options.obstacles)));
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
      const int col = (c.go != 0 && c.go != 1)       ? 1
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

absl::StatusOr<std::string> ReadInput(const std::string& path) {
  if (path == "-") {
    std::ostringstream s;
    s << std::cin.rdbuf();
    return s.str();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::NotFoundError(
        absl::StrCat("--input: cannot open \"", path, "\""));
  }
  return std::string(std::istreambuf_iterator<char>(in),
                     std::istreambuf_iterator<char>());
}

absl::Status WriteOutput(const std::string& path, absl::string_view contents) {
  if (path == "-") {
    std::cout.write(contents.data(), contents.size());
    std::cout.flush();
    if (!std::cout) return absl::UnavailableError("cannot write to stdout");
    return absl::OkStatus();
  }
  const std::string tmp = absl::StrCat(path, ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      return absl::NotFoundError(
          absl::StrCat("--output: cannot create \"", tmp, "\""));
    }
    out.write(contents.data(), contents.size());
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      return absl::DataLossError(absl::StrCat("cannot write \"", tmp, "\""));
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return absl::NotFoundError(
        absl::StrCat("--output: cannot rename to \"", path, "\""));
  }
  return absl::OkStatus();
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

int ExitCode(const absl::Status& status) {
  switch (status.code()) {
    case absl::StatusCode::kOk:
      return 0;
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kNotFound:
    case absl::StatusCode::kOutOfRange:
      return 2;
    default:
      return 1;
  }
}

}  // namespace roboemu::client

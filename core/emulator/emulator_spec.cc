#include "core/emulator/emulator_spec.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/base/status_macros.h"

namespace roboemu {
namespace {

constexpr int kMaxObstacles = 16;

absl::Status CheckRange(const char* field, const Range& r) {
  if (!(std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo < r.hi)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "emulator.%s: must be finite with lo < hi, got [%g, %g]", field, r.lo,
        r.hi));
  }
  return absl::OkStatus();
}

EmulatorSpec SensorsSpec(std::string name, const std::string& env, double lo_x,
                         double hi_x, double lo_y, double hi_y,
                         int num_obstacles) {
  EmulatorSpec spec;
  spec.name = std::move(name);
  spec.kind = EmulatorKind::kSensors;
  spec.environment = env == "straight" ? StraightWall(spec.wall_thickness)
                                       : LShapedWall(spec.wall_thickness);
  spec.num_obstacles = num_obstacles;
  spec.x = {lo_x, hi_x};
  spec.y = {lo_y, hi_y};
  spec.theta = {-kPi, kPi};
  if (num_obstacles > 0) {
    spec.obstacle_x = spec.x;
    spec.obstacle_y = spec.y;
    spec.obstacle_theta = spec.theta;
  }
  spec.dynamics.vehicle_width = spec.vehicle.width;
  return spec;
}

}  // namespace

std::vector<std::string> StandardEmulatorNames() {
  return {"en1", "en2", "en3", "en4", "dyn1", "en1_wide"};
}

absl::StatusOr<EmulatorSpec> StandardEmulatorSpec(absl::string_view name) {
  const double wt = EmulatorSpec().wall_thickness;
  // docs/model.md §6 pattern ranges.
  if (name == "en1")
    return SensorsSpec("en1", "straight", 0, 6, wt - 0.5, wt + 4, 0);
  if (name == "en2") {
    return SensorsSpec("en2", "l_shape", wt - 0.5, wt + 4, wt - 0.5, wt + 4, 0);
  }
  if (name == "en3")
    return SensorsSpec("en3", "straight", 0, 6, wt - 0.5, wt + 4, 1);
  if (name == "en4") {
    return SensorsSpec("en4", "l_shape", wt - 0.5, wt + 4, wt - 0.5, wt + 4, 1);
  }
  // docs/model.md §8: en1v1's wider range.
  if (name == "en1_wide") {
    return SensorsSpec("en1_wide", "straight", 0, 6, wt - 2, wt + 8, 0);
  }
  if (name == "dyn1") {
    EmulatorSpec spec;
    spec.name = "dyn1";
    spec.kind = EmulatorKind::kDynamics;
    spec.environment = StraightWall(spec.wall_thickness);
    spec.dynamics.vehicle_width = spec.vehicle.width;
    return spec;
  }
  return absl::NotFoundError(
      absl::StrFormat("emulator.name: no standard emulator \"%s\" (one of %s)",
                      name, absl::StrJoin(StandardEmulatorNames(), ", ")));
}

absl::Status ValidateEmulatorSpec(const EmulatorSpec& spec) {
  if (spec.name.empty()) {
    return absl::InvalidArgumentError("emulator.name: must not be empty");
  }
  if (spec.name.find_first_of("\n\r") != std::string::npos) {
    return absl::InvalidArgumentError(
        "emulator.name: must not contain line breaks");
  }
  if (spec.kind == EmulatorKind::kSensors) {
    RETURN_IF_ERROR(ValidateVehicleGeometry(spec.vehicle));
    RETURN_IF_ERROR(ValidateEnvironment(spec.environment));
    if (spec.num_obstacles < 0 || spec.num_obstacles > kMaxObstacles) {
      return absl::InvalidArgumentError(
          absl::StrFormat("emulator.num_obstacles: must be in [0, %d], got %d",
                          kMaxObstacles, spec.num_obstacles));
    }
    RETURN_IF_ERROR(CheckRange("x", spec.x));
    RETURN_IF_ERROR(CheckRange("y", spec.y));
    RETURN_IF_ERROR(CheckRange("theta", spec.theta));
    if (spec.num_obstacles > 0) {
      RETURN_IF_ERROR(CheckRange("obstacle_x", spec.obstacle_x));
      RETURN_IF_ERROR(CheckRange("obstacle_y", spec.obstacle_y));
      RETURN_IF_ERROR(CheckRange("obstacle_theta", spec.obstacle_theta));
    }
  } else if (spec.kind == EmulatorKind::kDynamics) {
    RETURN_IF_ERROR(ValidateDynamicsOptions(spec.dynamics));
    // The steering formulas take W from the dynamics options; one vehicle
    // must not have two widths.
    if (spec.dynamics.vehicle_width != spec.vehicle.width) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "emulator.dynamics.vehicle_width: must equal vehicle.width (%g), "
          "got %g",
          spec.vehicle.width, spec.dynamics.vehicle_width));
    }
    if (!(spec.zero_angle_probability >= 0.0 &&
          spec.zero_angle_probability <= 1.0)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "emulator.zero_angle_probability: must be in [0, 1], got %g",
          spec.zero_angle_probability));
    }
  } else {
    return absl::InvalidArgumentError(absl::StrFormat(
        "emulator.kind: unknown kind %d", static_cast<int>(spec.kind)));
  }
  if (!std::isfinite(spec.wall_thickness)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("emulator.wall_thickness: must be finite, got %g",
                        spec.wall_thickness));
  }
  return absl::OkStatus();
}

int NumInputs(const EmulatorSpec& spec) {
  return spec.kind == EmulatorKind::kDynamics ? 3 : 3 + 3 * spec.num_obstacles;
}

int NumOutputs(const EmulatorSpec& spec) {
  return spec.kind == EmulatorKind::kDynamics ? 3 : NumSensors(spec.vehicle);
}

std::vector<std::string> InputNames(const EmulatorSpec& spec) {
  if (spec.kind == EmulatorKind::kDynamics) return {"go", "turn", "angle"};
  std::vector<std::string> names = {"x", "y", "theta"};
  for (int k = 1; k <= spec.num_obstacles; ++k) {
    names.push_back(absl::StrCat("ox", k));
    names.push_back(absl::StrCat("oy", k));
    names.push_back(absl::StrCat("otheta", k));
  }
  return names;
}

std::vector<std::string> OutputNames(const EmulatorSpec& spec) {
  if (spec.kind == EmulatorKind::kDynamics)
    return {"forward", "left", "dtheta"};
  std::vector<std::string> names;
  for (int i = 0; i < NumSensors(spec.vehicle); ++i) {
    names.push_back(absl::StrCat("r", i));
  }
  return names;
}

}  // namespace roboemu

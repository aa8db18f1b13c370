// Everything needed to draw an emulator's patterns and to scale them
// (docs/model.md §6).
#ifndef ROBOEMU_CORE_EMULATOR_EMULATOR_SPEC_H_
#define ROBOEMU_CORE_EMULATOR_EMULATOR_SPEC_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/world/dynamics.h"
#include "core/world/environment.h"
#include "core/world/vehicle.h"

namespace roboemu {

// A closed interval [lo, hi] of an input (patterns draw from [lo, hi)).
struct Range {
  double lo = 0;
  double hi = 0;
};

enum class EmulatorKind { kSensors, kDynamics };

struct EmulatorSpec {
  // "en1".. or user-chosen.
  std::string name;
  EmulatorKind kind = EmulatorKind::kSensors;
  // Sensors emulators: the vehicle and its environment (built from
  // environment.name and wall_thickness by StandardEmulatorSpec).
  VehicleGeometry vehicle;
  Environment environment;
  double wall_thickness = 0.5;  // WT, docs/model.md §2
  // Obstructing vehicles per scene.
  int num_obstacles = 0;
  // Main pose region.
  Range x, y, theta;
  // Each obstructing vehicle's pose region.
  Range obstacle_x, obstacle_y, obstacle_theta;
  // Dynamics emulators. dynamics.vehicle_width should equal vehicle.width.
  DynamicsOptions dynamics;
  // dyn1: probability that a pattern's angle is exactly 0 (docs/model.md §6).
  double zero_angle_probability = 0.1;
};

// Returns the spec with the defaults of docs/model.md for "en1", "en2", "en3",
// "en4", "dyn1" and "en1_wide" (en1v1's wider range, docs/model.md §8);
// NotFound otherwise.
absl::StatusOr<EmulatorSpec> StandardEmulatorSpec(absl::string_view name);
std::vector<std::string> StandardEmulatorNames();

// Returns OK or InvalidArgument naming the field, e.g.
// "emulator.num_obstacles: must be in [0, 16], got -1".
absl::Status ValidateEmulatorSpec(const EmulatorSpec& spec);

// 3 + 3N for sensors, 3 for dynamics.
int NumInputs(const EmulatorSpec& spec);
// The number of sensors, or 3 for dynamics.
int NumOutputs(const EmulatorSpec& spec);
// x,y,theta,ox1,oy1,otheta1,... | go,turn,angle
std::vector<std::string> InputNames(const EmulatorSpec& spec);
// r0..r33 | forward,left,dtheta
std::vector<std::string> OutputNames(const EmulatorSpec& spec);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_EMULATOR_EMULATOR_SPEC_H_

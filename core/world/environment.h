// Environments as data: a list of wall half-planes (docs/model.md §3). A new
// layout needs no new code.
#ifndef ROBOEMU_CORE_WORLD_ENVIRONMENT_H_
#define ROBOEMU_CORE_WORLD_ENVIRONMENT_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/base/geometry.h"

namespace roboemu {

// The wall is the half-plane {q : normal . q < offset}; `normal` is the unit
// normal pointing out of the wall into free space. A point exactly on the
// face (normal . q == offset) is outside.
struct Wall {
  Vec2 normal;
  double offset = 0.0;
};

struct Environment {
  std::string name;
  std::vector<Wall> walls;
};

// docs/model.md §3 "straight": a = (0, 1), b = WT.
Environment StraightWall(double wall_thickness);
// docs/model.md §3 "l_shape": the straight wall plus a = (1, 0), b = WT.
Environment LShapedWall(double wall_thickness);

// Returns the environment named "straight" or "l_shape"; InvalidArgument
// otherwise.
absl::StatusOr<Environment> NamedEnvironment(absl::string_view name,
                                             double wall_thickness);
std::vector<std::string> NamedEnvironmentNames();

// Returns OK when every wall has a finite unit normal (|1 - |a|| <= 1e-9)
// and a finite offset; any number of walls (also 0) is allowed.
absl::Status ValidateEnvironment(const Environment& environment);

// Returns `environment` moved by the rigid motion q -> R(rotation) q + shift.
Environment TransformEnvironment(const Environment& environment,
                                 double rotation, Vec2 shift);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_WORLD_ENVIRONMENT_H_

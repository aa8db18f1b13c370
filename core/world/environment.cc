#include "core/world/environment.h"

#include <cmath>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace roboemu {

Environment StraightWall(double wall_thickness) {
  return {"straight", {{{0.0, 1.0}, wall_thickness}}};
}

Environment LShapedWall(double wall_thickness) {
  return {"l_shape",
          {{{0.0, 1.0}, wall_thickness}, {{1.0, 0.0}, wall_thickness}}};
}

std::vector<std::string> NamedEnvironmentNames() {
  return {"straight", "l_shape"};
}

absl::StatusOr<Environment> NamedEnvironment(absl::string_view name,
                                             double wall_thickness) {
  if (!std::isfinite(wall_thickness)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "environment.wall_thickness: must be finite, got %g", wall_thickness));
  }
  if (name == "straight") return StraightWall(wall_thickness);
  if (name == "l_shape") return LShapedWall(wall_thickness);
  return absl::InvalidArgumentError(
      absl::StrFormat("environment.name: must be one of %s, got \"%s\"",
                      absl::StrJoin(NamedEnvironmentNames(), ", "), name));
}

absl::Status ValidateEnvironment(const Environment& environment) {
  for (size_t i = 0; i < environment.walls.size(); ++i) {
    const Wall& w = environment.walls[i];
    const double norm = std::hypot(w.normal.x, w.normal.y);
    if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-9) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "environment.walls[%d].normal: must be a finite unit vector, got "
          "(%g, %g)",
          i, w.normal.x, w.normal.y));
    }
    if (!std::isfinite(w.offset)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "environment.walls[%d].offset: must be finite, got %g", i, w.offset));
    }
  }
  return absl::OkStatus();
}

Environment TransformEnvironment(const Environment& environment,
                                 double rotation, Vec2 shift) {
  const double c = std::cos(rotation), s = std::sin(rotation);
  Environment out = environment;
  for (Wall& w : out.walls) {
    // a' = R a; the face a.q = b moves to a'.(R q + shift) = b + a'.shift.
    const Vec2 a{c * w.normal.x - s * w.normal.y,
                 s * w.normal.x + c * w.normal.y};
    w.normal = a;
    w.offset += Dot(a, shift);
  }
  return out;
}

}  // namespace roboemu

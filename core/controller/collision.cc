#include "core/controller/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace roboemu {
namespace {

// Bodies closer than this along an axis only touch: it absorbs the rounding
// of the rotations (sin(pi) is 1.2e-16, not 0), far below any real overlap.
constexpr double kContactTolerance = 1e-12;

// Whether `b`'s corners, projected on `a`'s own body axes, leave a gap to
// `a`'s extent along one of them. Working in a's frame keeps a's extent
// exact.
bool SeparatedAlongAxesOf(const VehicleGeometry& g, const Pose& a,
                          const Pose& b) {
  Vec2 corners[4];
  VehicleCorners(g, b, corners);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double lo[2] = {kInf, kInf}, hi[2] = {-kInf, -kInf};
  for (const Vec2& corner : corners) {
    const Vec2 q = WorldToBody(a, corner);
    const double c[2] = {q.x, q.y};
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], c[k]);
      hi[k] = std::max(hi[k], c[k]);
    }
  }
  const double own_lo[2] = {-g.dist_axle_rear, -0.5 * g.width};
  const double own_hi[2] = {g.dist_axle_front, 0.5 * g.width};
  for (int k = 0; k < 2; ++k) {
    if (hi[k] <= own_lo[k] + kContactTolerance ||
        lo[k] >= own_hi[k] - kContactTolerance) {
      return true;
    }
  }
  return false;
}

}  // namespace

bool BodyHitsWall(const VehicleGeometry& geometry, const Pose& pose,
                  const Wall& wall) {
  Vec2 corners[4];
  VehicleCorners(geometry, pose, corners);
  for (const Vec2& q : corners) {
    if (Dot(wall.normal, q) < wall.offset) return true;
  }
  return false;
}

bool BodiesOverlap(const VehicleGeometry& geometry, const Pose& a,
                   const Pose& b) {
  // Separating-axis test: the four edge normals are a's and b's body axes.
  return !SeparatedAlongAxesOf(geometry, a, b) &&
         !SeparatedAlongAxesOf(geometry, b, a);
}

bool VehicleCollides(const VehicleGeometry& geometry,
                     const Environment& environment,
                     absl::Span<const Pose> poses, int index) {
  const Pose& self = poses[index];
  for (const Wall& wall : environment.walls) {
    if (BodyHitsWall(geometry, self, wall)) return true;
  }
  for (int j = 0; j < static_cast<int>(poses.size()); ++j) {
    if (j != index && BodiesOverlap(geometry, self, poses[j])) return true;
  }
  return false;
}

}  // namespace roboemu

#include "core/controller/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace roboemu {
namespace {

// Bodies closer than this along an axis only touch: it absorbs the rounding
// of the rotations (sin(pi) is 1.2e-16, not 0), far below any real overlap.
constexpr double kContactTolerance = 1e-12;

// Adds the pull-back of a gradient `g` at `point`, a point fixed to the body
// at `body`, to d (x, y, theta) of that body: d point / d theta is
// point - (x, y) turned by a right angle.
void AddPointGradient(const Pose& body, Vec2 point, Vec2 g, double d[3]) {
  d[0] += g.x;
  d[1] += g.y;
  d[2] += g.y * (point.x - body.x) - g.x * (point.y - body.y);
}

// The widest gap between `a`'s body and the corners of another along one of
// a's body axes (negative: the least overlap), and what sets it.
struct AxisGap {
  double gap = -std::numeric_limits<double>::infinity();
  int corner = 0;     // the other body's corner at the gap
  int axis = 0;       // 0: a's u axis, 1: its v axis
  double side = 1.0;  // +1: beyond a's high end, -1: below its low end
};

AxisGap WidestGapAlongAxesOf(const VehicleGeometry& g, const Pose& a,
                             const Vec2 corners[4]) {
  const double own_lo[2] = {-g.dist_axle_rear, -0.5 * g.width};
  const double own_hi[2] = {g.dist_axle_front, 0.5 * g.width};
  Vec2 body[4];
  for (int i = 0; i < 4; ++i) body[i] = WorldToBody(a, corners[i]);
  AxisGap widest;
  for (int k = 0; k < 2; ++k) {
    int lowest = 0, highest = 0;
    auto along = [&](int i) { return k == 0 ? body[i].x : body[i].y; };
    for (int i = 1; i < 4; ++i) {
      if (along(i) < along(lowest)) lowest = i;
      if (along(i) > along(highest)) highest = i;
    }
    if (along(lowest) - own_hi[k] > widest.gap) {
      widest = {along(lowest) - own_hi[k], lowest, k, 1.0};
    }
    if (own_lo[k] - along(highest) > widest.gap) {
      widest = {own_lo[k] - along(highest), highest, k, -1.0};
    }
  }
  return widest;
}

// Whether `b`'s corners, projected on `a`'s own body axes, leave a gap to
// `a`'s extent along one of them (a gap within kContactTolerance of zero
// only touches). Working in a's frame keeps a's extent exact.
bool SeparatedAlongAxesOf(const VehicleGeometry& g, const Pose& a,
                          const Pose& b) {
  Vec2 corners[4];
  VehicleCorners(g, b, corners);
  return WidestGapAlongAxesOf(g, a, corners).gap >= -kContactTolerance;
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

double BodyClearance(const VehicleGeometry& geometry, const Pose& a,
                     const Pose& b, double d_a[3], double d_b[3]) {
  const Pose* poses[2] = {&a, &b};
  double* grads[2] = {d_a, d_b};
  Vec2 corners[2][4];
  VehicleCorners(geometry, a, corners[0]);
  VehicleCorners(geometry, b, corners[1]);
  const bool with_gradient = d_a != nullptr && d_b != nullptr;
  if (with_gradient) {
    for (int i = 0; i < 3; ++i) d_a[i] = d_b[i] = 0.0;
  }
  // Separating axes: in 2-D the widest gap along the four edge normals is
  // minus the penetration depth when the bodies overlap.
  int owner = 0;
  AxisGap gap = WidestGapAlongAxesOf(geometry, a, corners[1]);
  const AxisGap of_b = WidestGapAlongAxesOf(geometry, b, corners[0]);
  if (of_b.gap > gap.gap) {
    gap = of_b;
    owner = 1;
  }
  if (gap.gap <= 0.0) {
    if (with_gradient) {
      // gap = side * (n . (q - p)) - const, n the owner's axis, q the
      // other's corner, p the owner's position.
      const Pose& own = *poses[owner];
      const Vec2 n = BodyDirectionToWorld(
          own, gap.axis == 0 ? Vec2{1.0, 0.0} : Vec2{0.0, 1.0});
      const Vec2 q = corners[1 - owner][gap.corner];
      AddPointGradient(*poses[1 - owner], q, gap.side * n, grads[1 - owner]);
      // d n / d theta is n turned by a right angle.
      const Vec2 w = q - Vec2{own.x, own.y};
      double* d = grads[owner];
      d[0] -= gap.side * n.x;
      d[1] -= gap.side * n.y;
      d[2] += gap.side * (n.x * w.y - n.y * w.x);
    }
    return gap.gap;
  }
  // Apart: the closest points of two convex polygons include a corner of
  // one of them, so the distance is the least from a corner of either body
  // to an edge of the other.
  double best = std::numeric_limits<double>::infinity();
  int from = 0;
  Vec2 point, closest;
  for (int x = 0; x < 2; ++x) {
    const Vec2* edges = corners[1 - x];
    for (const Vec2& p : corners[x]) {
      for (int j = 0; j < 4; ++j) {
        const Vec2 s0 = edges[j], e = edges[(j + 1) % 4] - s0;
        const double t = std::clamp(Dot(p - s0, e) / Dot(e, e), 0.0, 1.0);
        const Vec2 c = s0 + t * e;
        const double d = std::hypot(p.x - c.x, p.y - c.y);
        if (d < best) {
          best = d;
          from = x;
          point = p;
          closest = c;
        }
      }
    }
  }
  if (with_gradient) {
    // The closest point moves with the other body: the distance is
    // stationary in t where t is inside (0, 1).
    const Vec2 g = (1.0 / best) * (point - closest);
    AddPointGradient(*poses[from], point, g, grads[from]);
    AddPointGradient(*poses[1 - from], closest, -1.0 * g, grads[1 - from]);
  }
  return best;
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

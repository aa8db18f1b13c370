// The collision test of docs/model.md §10: bodies against walls and against
// each other, after every update of a rollout.
#ifndef ROBOEMU_CORE_CONTROLLER_COLLISION_H_
#define ROBOEMU_CORE_CONTROLLER_COLLISION_H_

#include "absl/types/span.h"
#include "core/base/geometry.h"
#include "core/world/environment.h"
#include "core/world/vehicle.h"

namespace roboemu {

// Returns true when one of the body's corners at `pose` lies strictly
// inside `wall` (a . q < b); a corner exactly on the face does not count.
bool BodyHitsWall(const VehicleGeometry& geometry, const Pose& pose,
                  const Wall& wall);

// Returns true when the interiors of the two bodies intersect: no edge
// normal of either rectangle is a separating axis. Bodies that only touch,
// along an edge or at a corner, do not overlap; projections that overlap by
// at most 1e-12 m (the rounding of the rotations) count as touching.
bool BodiesOverlap(const VehicleGeometry& geometry, const Pose& a,
                   const Pose& b);

// The signed distance between the bodies at `a` and `b` (docs/model.md §2):
// the Euclidean distance between the rectangles when they are apart, 0 when
// they touch, and minus the penetration depth (the shortest translation that
// separates them, along one of the four edge normals) when they overlap.
// When `d_a` and `d_b` are non-null they receive d clearance / d (x, y,
// theta) of `a` and of `b`, exact wherever the closest features are unique.
double BodyClearance(const VehicleGeometry& geometry, const Pose& a,
                     const Pose& b, double d_a[3] = nullptr,
                     double d_b[3] = nullptr);

// Returns true when vehicle `index` of `poses` hits a wall of `environment`
// or overlaps any other vehicle of `poses`.
bool VehicleCollides(const VehicleGeometry& geometry,
                     const Environment& environment,
                     absl::Span<const Pose> poses, int index);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_COLLISION_H_

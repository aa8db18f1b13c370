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

// Returns true when vehicle `index` of `poses` hits a wall of `environment`
// or overlaps any other vehicle of `poses`.
bool VehicleCollides(const VehicleGeometry& geometry,
                     const Environment& environment,
                     absl::Span<const Pose> poses, int index);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_COLLISION_H_

// The vehicle dynamics of docs/model.md §5 (seed section 2.2 made exact).
#ifndef ROBOEMU_CORE_WORLD_DYNAMICS_H_
#define ROBOEMU_CORE_WORLD_DYNAMICS_H_

#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "core/base/geometry.h"
#include "core/world/vehicle.h"

namespace roboemu {

enum class SteeringModel { kSeed, kAckermann };

struct DynamicsOptions {
  // Arc length s of the front-axle centre per control interval (metres).
  double dist_per_interval = 0.25;
  // Steering model: the seed's scale-factor model or Ackermann.
  SteeringModel steering = SteeringModel::kSeed;
  // Seed model: inside-wheel angle = steer_scale * control angle (SF > 1).
  double steer_scale = 1.2;
  // Ackermann model: front axle to rear axle L.
  double wheelbase = 1.5;
  // Largest control angle (radians).
  double max_steer = 0.6;
  // Vehicle width W (the front wheels sit at v = +/-W/2), docs/model.md §2; the
  // emulator spec copies its vehicle's width here.
  double vehicle_width = VehicleGeometry().width;
};

// Below this control angle the motion is straight (docs/model.md §5).
inline constexpr double kStraightAngleThreshold = 1e-9;

// Returns OK or InvalidArgument naming the field ("dynamics.steer_scale: must
// be > 1, got 1"). Checks SF > 1 and SF * max_steer < pi/2 (seed) and
// max_steer < atan(L / W) (ackermann).
absl::Status ValidateDynamicsOptions(const DynamicsOptions& options);

// Control vector (docs/model.md §5).
struct Control {
  int go = 1;          // 0 = stop, 1 = go
  int turn = 1;        // -1 = right, +1 = left
  double angle = 0.0;  // outside front wheel, in [0, max_steer]
};

// Returns OK or InvalidArgument ("control.go: must be 0 or 1, got 2").
absl::Status ValidateControl(const DynamicsOptions& options,
                             const Control& control);

// Movement in the body frame at the start of the interval.
struct Movement {
  double forward = 0;  // along the heading
  double left = 0;     // to the left
  double dtheta = 0;   // change of heading, counter-clockwise positive
};

// Returns the movement for one interval (docs/model.md §5). Inputs must be
// valid.
Movement ComputeMovement(const DynamicsOptions& options,
                         const Control& control);

// Returns the pose after `movement` (docs/model.md §5 pose update, theta
// wrapped).
Pose StepPose(const Pose& pose, const Movement& movement);

// Returns start followed by one pose per control.
std::vector<Pose> Rollout(const DynamicsOptions& options, const Pose& start,
                          absl::Span<const Control> controls);

struct MovementBounds {
  Movement lo, hi;
};

// Returns the exact componentwise bounds of ComputeMovement over the control
// domain go in {0,1}, turn in {-1,+1}, angle in {0} U [1e-9, max_steer].
MovementBounds ComputeMovementBounds(const DynamicsOptions& options);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_WORLD_DYNAMICS_H_

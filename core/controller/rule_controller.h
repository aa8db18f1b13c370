// The hand-written baseline of docs/model.md §10: hold the wall's side
// distance (1.0 m when the wall is on the right, 2.5 m when on the left)
// and steer fully towards the wanted heading.
#ifndef ROBOEMU_CORE_CONTROLLER_RULE_CONTROLLER_H_
#define ROBOEMU_CORE_CONTROLLER_RULE_CONTROLLER_H_

#include <vector>

#include "absl/status/statusor.h"
#include "core/base/eigen.h"
#include "core/controller/steering_policy.h"
#include "core/world/vehicle.h"

namespace roboemu {

struct RuleControllerOptions {
  // Wanted distance between the vehicle's side and the wall (metres).
  double right_wall_distance = 1.0;
  double left_wall_distance = 2.5;
  // Wanted heading off the lane per metre of distance error (rad/m), and
  // its bound (rad).
  double distance_gain = 0.7;
  double max_approach_heading = 0.3;
  // Below this heading error (rad) the rule drives straight: about one
  // turning step's heading change at the defaults (0.045-0.049). Turning
  // steps drift sideways and lose forward progress, so a narrower band
  // makes the rule weave.
  double heading_deadband = 0.05;
};

// Reads only the controller inputs (docs/model.md §10). The wall is taken
// to be on the right when a right sensor sees anything within range, else
// on the left when a left sensor does. Every side sensor that sees it gives
// an estimate of the front axle's distance from the wall,
// (r + W/2) cos(phi) -/+ u sin(phi) for a sensor at body u and the heading
// phi off the lane (from lane_cos, lane_sin); their mean sets the wanted
// heading off the lane, distance_gain times the distance error, capped.
// With no wall in sight the wanted heading is the lane's. Immutable;
// thread-safe.
class RuleController : public SteeringPolicy {
 public:
  // Returns InvalidArgument for an invalid geometry, max_steer <= 0 or a
  // negative option.
  static absl::StatusOr<RuleController> Create(
      const VehicleGeometry& geometry, double max_steer,
      const RuleControllerOptions& options);

  void Steer(const Eigen::Ref<const MatrixXd>& inputs,
             Eigen::Ref<VectorXd> steer) const override;

 private:
  RuleController(const VehicleGeometry& geometry, double max_steer,
                 const RuleControllerOptions& options);

  // Returns the steering angle for one vehicle's inputs.
  double SteerOne(const Eigen::Ref<const VectorXd>& input) const;

  // Constant after construction.
  VehicleGeometry geometry_;
  double max_steer_;
  RuleControllerOptions options_;
  std::vector<Sensor> sensors_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_RULE_CONTROLLER_H_

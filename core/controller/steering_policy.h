// The controller interface of docs/model.md §10: what a controller reads,
// what it returns and the control its output stands for.
#ifndef ROBOEMU_CORE_CONTROLLER_STEERING_POLICY_H_
#define ROBOEMU_CORE_CONTROLLER_STEERING_POLICY_H_

#include "absl/types/span.h"
#include "core/base/eigen.h"
#include "core/world/dynamics.h"

namespace roboemu {

// Below this |steer| the control is straight motion (docs/model.md §10).
inline constexpr double kDefaultStraightBelow = 0.02;

// Inputs of a controller with `num_sensors` readings: r0 ... r{n-1} in
// metres, then lane_cos and lane_sin.
inline int NumControllerInputs(int num_sensors) { return num_sensors + 2; }

// Writes the inputs of a vehicle at heading `theta` whose lane heads
// `lane_heading` into `column` (NumControllerInputs(readings.size())):
// the readings, then cos and sin of wrap(lane_heading - theta).
void FillControllerInputs(absl::Span<const double> readings, double theta,
                          double lane_heading, Eigen::Ref<VectorXd> column);

// Returns the control a steering angle stands for (docs/model.md §10):
// go = 1; straight (1, +1, 0) when |steer| < straight_below; else
// (1, +1, steer) or (1, -1, -steer). The angle is capped at max_steer.
Control SteerToControl(double steer, double straight_below, double max_steer);

// Anything that steers a vehicle from its readings: a trained controller or
// a hand-written rule. Implementations are immutable and safe for
// concurrent calls from any number of threads.
class SteeringPolicy {
 public:
  virtual ~SteeringPolicy() = default;

  // inputs: one vehicle per column, NumControllerInputs(num_sensors) rows.
  // Writes one steering angle per column into `steer` (radians, positive to
  // the left, within [-max_steer, max_steer]).
  virtual void Steer(const Eigen::Ref<const MatrixXd>& inputs,
                     Eigen::Ref<VectorXd> steer) const = 0;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_STEERING_POLICY_H_

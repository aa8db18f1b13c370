#include "core/controller/rule_controller.h"

#include <algorithm>
#include <cmath>

#include "core/base/status_macros.h"
#include "core/controller/option_checks.h"

namespace roboemu {
namespace {

// A reading this close to R is "nothing in range".
constexpr double kInRangeMargin = 1e-9;

}  // namespace

RuleController::RuleController(const VehicleGeometry& geometry,
                               double max_steer,
                               const RuleControllerOptions& options)
    : geometry_(geometry),
      max_steer_(max_steer),
      options_(options),
      sensors_(SensorLayout(geometry)) {}

absl::StatusOr<RuleController> RuleController::Create(
    const VehicleGeometry& geometry, double max_steer,
    const RuleControllerOptions& options) {
  RETURN_IF_ERROR(ValidateVehicleGeometry(geometry));
  RETURN_IF_ERROR(
      CheckFields("rule", {{"max_steer", max_steer}}, /*positive=*/true));
  RETURN_IF_ERROR(
      CheckFields("rule",
                  {{"right_wall_distance", options.right_wall_distance},
                   {"left_wall_distance", options.left_wall_distance},
                   {"distance_gain", options.distance_gain},
                   {"max_approach_heading", options.max_approach_heading},
                   {"heading_deadband", options.heading_deadband}},
                  /*positive=*/false));
  return RuleController(geometry, max_steer, options);
}

double RuleController::SteerOne(const Eigen::Ref<const VectorXd>& in) const {
  const int n = static_cast<int>(sensors_.size());
  const double range = geometry_.sensor_range - kInRangeMargin;
  // lane_sin = sin(lane - theta): the heading off the lane is its negative.
  const double phi = -std::atan2(in(n + 1), in(n));
  // +1: wall on the right, -1: on the left, 0: none in sight.
  double side = 0.0;
  for (Face face : {Face::kRight, Face::kLeft}) {
    for (int i = 0; i < n && side == 0.0; ++i) {
      if (sensors_[i].face == face && in(i) < range) {
        side = face == Face::kRight ? 1.0 : -1.0;
      }
    }
  }
  double wanted = 0.0;
  if (side != 0.0) {
    const Face face = side > 0.0 ? Face::kRight : Face::kLeft;
    double sum = 0.0;
    int count = 0;
    for (int i = 0; i < n; ++i) {
      if (sensors_[i].face != face || !(in(i) < range)) continue;
      sum += (in(i) + 0.5 * geometry_.width) * std::cos(phi) -
             side * sensors_[i].position.x * std::sin(phi);
      ++count;
    }
    const double target =
        0.5 * geometry_.width + (side > 0.0 ? options_.right_wall_distance
                                            : options_.left_wall_distance);
    // Too close (positive error): turn away from the wall.
    const double error = target - sum / count;
    wanted = side * std::clamp(options_.distance_gain * error,
                               -options_.max_approach_heading,
                               options_.max_approach_heading);
  }
  const double turn = wanted - phi;
  if (std::abs(turn) < options_.heading_deadband) return 0.0;
  return turn > 0.0 ? max_steer_ : -max_steer_;
}

void RuleController::Steer(const Eigen::Ref<const MatrixXd>& inputs,
                           Eigen::Ref<VectorXd> steer) const {
  for (Eigen::Index j = 0; j < inputs.cols(); ++j) {
    steer(j) = SteerOne(inputs.col(j));
  }
}

}  // namespace roboemu

#include "core/controller/steering_policy.h"

#include <algorithm>
#include <cmath>

#include "core/base/geometry.h"

namespace roboemu {

void FillControllerInputs(absl::Span<const double> readings, double theta,
                          double lane_heading, Eigen::Ref<VectorXd> column) {
  const int n = static_cast<int>(readings.size());
  for (int i = 0; i < n; ++i) column(i) = readings[i];
  const double relative = WrapAngle(lane_heading - theta);
  column(n) = std::cos(relative);
  column(n + 1) = std::sin(relative);
}

Control SteerToControl(double steer, double straight_below, double max_steer) {
  if (std::abs(steer) < straight_below) return {1, 1, 0.0};
  return {1, steer > 0.0 ? 1 : -1, std::min(std::abs(steer), max_steer)};
}

}  // namespace roboemu

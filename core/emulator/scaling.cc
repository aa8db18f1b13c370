#include "core/emulator/scaling.h"

#include <cmath>

#include "absl/strings/str_format.h"
#include "core/world/dynamics.h"

namespace roboemu {

LinearScaling::LinearScaling(VectorXd lo, VectorXd hi)
    : lo_(std::move(lo)),
      hi_(std::move(hi)),
      mid_(0.5 * (hi_ + lo_)),
      half_(0.5 * (hi_ - lo_)) {}

absl::StatusOr<LinearScaling> LinearScaling::Create(VectorXd lo, VectorXd hi) {
  if (lo.size() != hi.size()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("scaling.hi: must have the size of lo (%d), got %d",
                        lo.size(), hi.size()));
  }
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    if (!(std::isfinite(lo[i]) && std::isfinite(hi[i]) && lo[i] < hi[i])) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "scaling[%d]: must be finite with lo < hi, got [%g, %g]", i, lo[i],
          hi[i]));
    }
  }
  return LinearScaling(std::move(lo), std::move(hi));
}

MatrixXd LinearScaling::ToScaled(
    const Eigen::Ref<const MatrixXd>& physical) const {
  return (physical.colwise() - mid_).array().colwise() / half_.array();
}

MatrixXd LinearScaling::ToPhysical(
    const Eigen::Ref<const MatrixXd>& scaled) const {
  return (scaled.array().colwise() * half_.array()).matrix().colwise() + mid_;
}

VectorXd LinearScaling::PhysicalPerScaled() const { return half_; }

LinearScaling InputScaling(const EmulatorSpec& spec) {
  VectorXd lo(NumInputs(spec)), hi(NumInputs(spec));
  if (spec.kind == EmulatorKind::kDynamics) {
    lo << 0.0, -1.0, 0.0;
    hi << 1.0, 1.0, spec.dynamics.max_steer;
  } else {
    lo.head(3) << spec.x.lo, spec.y.lo, spec.theta.lo;
    hi.head(3) << spec.x.hi, spec.y.hi, spec.theta.hi;
    for (int k = 0; k < spec.num_obstacles; ++k) {
      lo.segment(3 + 3 * k, 3) << spec.obstacle_x.lo, spec.obstacle_y.lo,
          spec.obstacle_theta.lo;
      hi.segment(3 + 3 * k, 3) << spec.obstacle_x.hi, spec.obstacle_y.hi,
          spec.obstacle_theta.hi;
    }
  }
  auto scaling = LinearScaling::Create(lo, hi);
  // A valid spec has lo < hi everywhere.
  return *std::move(scaling);
}

LinearScaling OutputScaling(const EmulatorSpec& spec) {
  VectorXd lo(NumOutputs(spec)), hi(NumOutputs(spec));
  if (spec.kind == EmulatorKind::kDynamics) {
    const MovementBounds b = ComputeMovementBounds(spec.dynamics);
    lo << b.lo.forward, b.lo.left, b.lo.dtheta;
    hi << b.hi.forward, b.hi.left, b.hi.dtheta;
    for (int i = 0; i < 3; ++i) {
      if (!(lo[i] < hi[i])) {
        lo[i] -= 1.0;
        hi[i] += 1.0;
      }
    }
  } else {
    lo.setConstant(-spec.vehicle.sensor_range);
    hi.setConstant(spec.vehicle.sensor_range);
  }
  auto scaling = LinearScaling::Create(lo, hi);
  return *std::move(scaling);
}

}  // namespace roboemu

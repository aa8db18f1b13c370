// Linear scaling of inputs and targets to [-1, 1] (docs/model.md §6).
#ifndef ROBOEMU_CORE_EMULATOR_SCALING_H_
#define ROBOEMU_CORE_EMULATOR_SCALING_H_

#include "absl/status/statusor.h"
#include "core/base/eigen.h"
#include "core/emulator/emulator_spec.h"

namespace roboemu {

// Maps each dimension's [lo, hi] to [-1, 1]. Immutable; thread-safe.
class LinearScaling {
 public:
  // Returns InvalidArgument unless lo and hi have the same size, are finite
  // and lo < hi in every dimension.
  static absl::StatusOr<LinearScaling> Create(VectorXd lo, VectorXd hi);

  int dims() const { return static_cast<int>(lo_.size()); }
  const VectorXd& lo() const { return lo_; }
  const VectorXd& hi() const { return hi_; }

  // physical, scaled: dims x P.
  MatrixXd ToScaled(const Eigen::Ref<const MatrixXd>& physical) const;
  MatrixXd ToPhysical(const Eigen::Ref<const MatrixXd>& scaled) const;
  // d physical / d scaled per dimension: (hi - lo) / 2.
  VectorXd PhysicalPerScaled() const;

 private:
  LinearScaling(VectorXd lo, VectorXd hi);

  VectorXd lo_, hi_;
  VectorXd mid_, half_;  // (hi + lo) / 2, (hi - lo) / 2
};

// Inputs from the spec's pattern ranges (dyn1: go [0,1], turn [-1,1], angle
// [0, max_steer]). The spec must be valid.
LinearScaling InputScaling(const EmulatorSpec& spec);
// Readings from [-R, R]; movement from ComputeMovementBounds. A degenerate
// bound (lo == hi) is widened by 1 on each side to stay invertible.
LinearScaling OutputScaling(const EmulatorSpec& spec);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_EMULATOR_SCALING_H_

// Where an emulator's error sits: every reading of a test set is
// put in one class (near a jump of the analytical model, obstructed by
// another vehicle, or the rest) and the squared error of the scaled outputs
// is split between the classes.
#ifndef ROBOEMU_CORE_EMULATOR_ERROR_BREAKDOWN_H_
#define ROBOEMU_CORE_EMULATOR_ERROR_BREAKDOWN_H_

#include <array>
#include <cstdint>

#include "absl/status/statusor.h"
#include "core/base/eigen.h"
#include "core/emulator/emulator_spec.h"

namespace roboemu {

// A reading's class. When several apply the first listed wins, so the
// classes partition the readings.
enum class ReadingClass : int {
  // Sensors: the scaled reading changes by more than kJumpThreshold when one
  // input moves by kJumpStep of its range (either way). Dynamics: the
  // pattern's angle lies in (0, kSmallAngle), next to the jump at angle 0.
  kNearJump = 0,
  // Sensors: the reading differs from the one of the same scene without the
  // obstructing vehicles (a vehicle occludes the beam or contains the
  // sensor).
  kObstructed = 1,
  kRest = 2,
};
inline constexpr int kNumReadingClasses = 3;

inline constexpr double kJumpThreshold = 0.25;  // scaled units
inline constexpr double kJumpStep = 0.02;       // fraction of a range
inline constexpr double kSmallAngle = 0.01;     // radians

// num_outputs x P classes of the analytical readings at `inputs` (physical,
// num_inputs x P). InvalidArgument for an invalid spec or a wrong shape.
absl::StatusOr<Eigen::MatrixXi> ClassifyReadings(
    const EmulatorSpec& spec, const Eigen::Ref<const MatrixXd>& inputs);

struct ErrorBreakdown {
  // Per class (indexed by ReadingClass): the fraction of the readings and
  // the share of the summed squared error. Each array sums to 1 (the error
  // shares are all 0 when the error is exactly 0).
  std::array<double, kNumReadingClasses> reading_share{};
  std::array<double, kNumReadingClasses> error_share{};
  int64_t readings = 0;
  double sum_squared_error = 0;  // scaled outputs
};

// Splits sum((targets - outputs)^2) by `classes`; every matrix is
// num_outputs x P, targets and outputs in scaled units. InvalidArgument for
// mismatched shapes or a class out of range.
absl::StatusOr<ErrorBreakdown> BreakDownError(
    const Eigen::Ref<const Eigen::MatrixXi>& classes,
    const Eigen::Ref<const MatrixXd>& scaled_targets,
    const Eigen::Ref<const MatrixXd>& scaled_outputs);

// The two steps on physical inputs, targets and emulator outputs (scaled
// with the spec's output ranges).
absl::StatusOr<ErrorBreakdown> ComputeErrorBreakdown(
    const EmulatorSpec& spec, const Eigen::Ref<const MatrixXd>& inputs,
    const Eigen::Ref<const MatrixXd>& targets,
    const Eigen::Ref<const MatrixXd>& outputs);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_EMULATOR_ERROR_BREAKDOWN_H_

// How well an emulator's derivatives match the analytical model's, since
// controllers train on d(reading)/d(pose): per output, the rms error of the
// emulator's Jacobian against central differences of the analytical model
// (docs/model.md §4-5), relative to the rms of the analytical derivative.
#ifndef ROBOEMU_CORE_EMULATOR_JACOBIAN_ACCURACY_H_
#define ROBOEMU_CORE_EMULATOR_JACOBIAN_ACCURACY_H_

#include <cstdint>
#include <functional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/base/eigen.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/trained_emulator.h"

namespace roboemu {

struct JacobianAccuracyOptions {
  int points = 1000;  // poses drawn as the emulator's test patterns are
  uint64_t seed = 1;
  // Central-difference step of the analytical derivative, as a fraction of
  // the input's range.
  double step = 1e-6;
  // A derivative is compared only where the analytical model is smooth
  // within this distance (physical units: m, rad) of the point along that
  // input: no jump, and no kink, closer than this.
  double jump_margin = 1e-3;
};

struct JacobianAccuracy {
  // Per output: sqrt(sum (J - J_model)^2 / sum J_model^2) over the compared
  // derivatives, in scaled units (docs/model.md §6) so that derivatives by
  // positions and by angles weigh alike. NaN where nothing was compared or
  // the model's derivatives are all 0.
  VectorXd relative_rms_error;
  double overall = 0.0;  // the same over every output
  int64_t compared = 0;  // derivatives compared (output x input x point)
  int64_t skipped = 0;   // within jump_margin of a jump or kink
  // The inputs differentiated: the poses (every input of a sensors
  // emulator; dynamics: the steering angle, go and turn being two-valued).
  std::vector<int> inputs;
};

// Jacobians at physical inputs (one query per row): one num_outputs x
// num_inputs matrix per row, d physical output / d physical input.
using JacobianFunction = std::function<absl::Status(
    const Eigen::Ref<const MatrixXd>& inputs, std::vector<MatrixXd>*)>;

// Measures `jacobian` against the analytical model of `spec` on
// options.points poses from Rng(options.seed). InvalidArgument for an
// invalid spec or options (naming the field).
absl::StatusOr<JacobianAccuracy> MeasureJacobianAccuracy(
    const EmulatorSpec& spec, const JacobianFunction& jacobian,
    const JacobianAccuracyOptions& options);

// The same for a trained emulator (TrainedEmulator::Query's Jacobians).
absl::StatusOr<JacobianAccuracy> MeasureJacobianAccuracy(
    const TrainedEmulator& emulator, const JacobianAccuracyOptions& options);

// The analytical model's own Jacobians by central differences, as the
// measure computes them (so measured against itself the error is 0).
JacobianFunction ModelJacobianFunction(const EmulatorSpec& spec,
                                       const JacobianAccuracyOptions& options);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_EMULATOR_JACOBIAN_ACCURACY_H_

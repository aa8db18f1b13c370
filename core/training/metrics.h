// The error measure of docs/model.md §7 on scaled outputs.
//
// rms_pct = 100 * sqrt(mean over patterns and outputs of (d - y)^2): a
// percentage of the width-1 range of a scaled output's modulus.
#ifndef ROBOEMU_CORE_TRAINING_METRICS_H_
#define ROBOEMU_CORE_TRAINING_METRICS_H_

#include "core/base/eigen.h"

namespace roboemu {

// Returns rms_pct over every entry. `targets` and `outputs` are both
// num_outputs x P (P >= 1) and scaled. Same shapes required (asserted).
double RmsPct(const Eigen::Ref<const MatrixXd>& targets,
              const Eigen::Ref<const MatrixXd>& outputs);

// Returns rms_pct of each output (row) separately: num_outputs values.
VectorXd RmsPctPerOutput(const Eigen::Ref<const MatrixXd>& targets,
                         const Eigen::Ref<const MatrixXd>& outputs);

// Returns the rms_pct on `test_targets` of the constant predictor that
// outputs, for each output, its mean over `train_targets`: the baseline a
// trained emulator must beat.
double ConstantPredictorRmsPct(const Eigen::Ref<const MatrixXd>& train_targets,
                               const Eigen::Ref<const MatrixXd>& test_targets);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_TRAINING_METRICS_H_

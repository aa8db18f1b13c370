#include "core/training/metrics.h"

#include <cassert>
#include <cmath>

namespace roboemu {

double RmsPct(const Eigen::Ref<const MatrixXd>& targets,
              const Eigen::Ref<const MatrixXd>& outputs) {
  assert(targets.rows() == outputs.rows() && targets.cols() == outputs.cols());
  if (targets.size() == 0) return 0.0;
  const double mean_sq =
      (targets - outputs).squaredNorm() / static_cast<double>(targets.size());
  return 100.0 * std::sqrt(mean_sq);
}

VectorXd RmsPctPerOutput(const Eigen::Ref<const MatrixXd>& targets,
                         const Eigen::Ref<const MatrixXd>& outputs) {
  assert(targets.rows() == outputs.rows() && targets.cols() == outputs.cols());
  if (targets.cols() == 0) return VectorXd::Zero(targets.rows());
  const VectorXd mean_sq =
      (targets - outputs).array().square().rowwise().sum() /
      static_cast<double>(targets.cols());
  return 100.0 * mean_sq.array().sqrt();
}

double ConstantPredictorRmsPct(const Eigen::Ref<const MatrixXd>& train_targets,
                               const Eigen::Ref<const MatrixXd>& test_targets) {
  assert(train_targets.rows() == test_targets.rows());
  VectorXd mean = VectorXd::Zero(train_targets.rows());
  if (train_targets.cols() > 0) mean = train_targets.rowwise().mean();
  const MatrixXd constant = mean.replicate(1, test_targets.cols());
  return RmsPct(test_targets, constant);
}

}  // namespace roboemu

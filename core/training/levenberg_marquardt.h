// Levenberg-Marquardt (damped Gauss-Newton) for the one-hidden-layer network
// in double: the trainer's kLevenbergMarquardt (core/training/trainer.h).
//
// J^T J and J^T e are accumulated over chunks of patterns in chunk order.
// Within a chunk, the Jacobian columns (one per pattern and output, stored
// transposed) are filled in fixed sub-blocks on the pool, then fixed column
// blocks of J^T J are updated on the pool, so every sum has the same order
// whatever the thread count. Everything is allocated at construction.
//
// Thread-safety: one instance serves one training run; its methods must not
// run concurrently, but they spread their work over the shared pool.
#ifndef ROBOEMU_CORE_TRAINING_LEVENBERG_MARQUARDT_H_
#define ROBOEMU_CORE_TRAINING_LEVENBERG_MARQUARDT_H_

#include <Eigen/Cholesky>
#include <vector>

#include "core/base/eigen.h"
#include "core/base/thread_pool.h"
#include "core/nn/mlp.h"
#include "core/nn/pattern_source.h"

namespace roboemu {

class LevenbergMarquardt {
 public:
  // For networks shaped like `mlp` on `patterns` (not owned: they must
  // outlive this object).
  LevenbergMarquardt(const Mlp<double>& mlp, const PatternSet& patterns);

  // Builds J^T J and J^T e at the network's weights; returns E there.
  // `pool` (not owned, may be null) runs the blocks, at most max_threads
  // (0 = all) at once.
  double Linearize(const Mlp<double>& mlp, ThreadPool* pool, int max_threads);

  // Replaces *step with the solution of (J^T J + damping I) step = -J^T e.
  // Returns false if the factorisation failed or the step is not finite.
  bool SolveStep(double damping, VectorXd* step);

 private:
  static constexpr int kSubBlock = 16;
  static constexpr int kColBlock = 64;

  // Fills the Jacobian columns and residuals of patterns
  // [first + offset, first + offset + n) of the current chunk.
  void FillJacobian(const Mlp<double>& mlp, int first, int offset, int n,
                    Mlp<double>::Workspace* ws);

  // Constant after construction.
  const int n_params_;
  const int num_outputs_;
  const MatrixXd& inputs_;   // Not owned.
  const MatrixXd& targets_;  // Not owned.
  int chunk_patterns_ = 1;

  MatrixXd jt_;         // n_params x (chunk patterns * outputs)
  VectorXd residuals_;  // y - d, same column order
  std::vector<Mlp<double>::Workspace> workspaces_;  // per sub-block
  MatrixXd jtj_;
  VectorXd jte_;
  MatrixXd system_;
  Eigen::LDLT<MatrixXd> ldlt_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_TRAINING_LEVENBERG_MARQUARDT_H_

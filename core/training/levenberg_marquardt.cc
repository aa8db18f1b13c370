#include "core/training/levenberg_marquardt.h"

#include <algorithm>
#include <cstdint>

#include "core/base/parallel_for.h"

namespace roboemu {

LevenbergMarquardt::LevenbergMarquardt(const Mlp<double>& mlp,
                                       const PatternSet& patterns)
    : n_params_(mlp.num_parameters()),
      num_outputs_(mlp.num_outputs()),
      inputs_(patterns.inputs),
      targets_(patterns.targets),
      ldlt_(mlp.num_parameters()) {
  // Keep one chunk's transposed Jacobian near 16 MB.
  const int64_t budget = int64_t{1} << 21;
  chunk_patterns_ = static_cast<int>(std::clamp<int64_t>(
      budget / (int64_t{n_params_} * num_outputs_), 1, 1024));
  chunk_patterns_ = std::min(chunk_patterns_, std::max(1, patterns.size()));
  jt_.resize(n_params_, int64_t{chunk_patterns_} * num_outputs_);
  residuals_.resize(int64_t{chunk_patterns_} * num_outputs_);
  const int sub_blocks = (chunk_patterns_ + kSubBlock - 1) / kSubBlock;
  for (int s = 0; s < sub_blocks; ++s) {
    workspaces_.emplace_back(mlp, kSubBlock);
  }
  jtj_.resize(n_params_, n_params_);
  jte_.resize(n_params_);
  system_.resize(n_params_, n_params_);
}

double LevenbergMarquardt::Linearize(const Mlp<double>& mlp, ThreadPool* pool,
                                     int max_threads) {
  jtj_.setZero();
  jte_.setZero();
  double error = 0.0;
  const int p = static_cast<int>(inputs_.cols());
  const int o = num_outputs_;
  for (int first = 0; first < p; first += chunk_patterns_) {
    const int n = std::min(chunk_patterns_, p - first);
    const int sub_blocks = (n + kSubBlock - 1) / kSubBlock;
    ParallelFor(
        pool, sub_blocks,
        [&](int s) {
          FillJacobian(mlp, first, s * kSubBlock,
                       std::min(kSubBlock, n - s * kSubBlock), &workspaces_[s]);
        },
        max_threads);
    const auto jt = jt_.leftCols(int64_t{n} * o);
    const auto r = residuals_.head(int64_t{n} * o);
    error += 0.5 * r.squaredNorm();
    const int col_blocks = (n_params_ + kColBlock - 1) / kColBlock;
    ParallelFor(
        pool, col_blocks + 1,
        [&](int b) {
          if (b == col_blocks) {
            jte_.noalias() += jt * r;
            return;
          }
          const int c0 = b * kColBlock;
          const int w = std::min(kColBlock, n_params_ - c0);
          jtj_.middleCols(c0, w).noalias() +=
              jt * jt.middleRows(c0, w).transpose();
        },
        max_threads);
  }
  return error;
}

bool LevenbergMarquardt::SolveStep(double damping, VectorXd* step) {
  system_ = jtj_;
  system_.diagonal().array() += damping;
  ldlt_.compute(system_);
  if (ldlt_.info() != Eigen::Success) return false;
  *step = ldlt_.solve(-jte_);
  return step->allFinite();
}

void LevenbergMarquardt::FillJacobian(const Mlp<double>& mlp, int first,
                                      int offset, int n,
                                      Mlp<double>::Workspace* ws) {
  const int h = mlp.hidden_units();
  const int ni = mlp.num_inputs();
  const int o = num_outputs_;
  const auto x = inputs_.middleCols(first + offset, n);
  mlp.Forward(x, ws);
  const auto w2 = mlp.w2();
  for (int q = 0; q < n; ++q) {
    const auto hq = ws->hidden.col(q).head(h);
    for (int k = 0; k < o; ++k) {
      const int64_t col = int64_t{offset + q} * o + k;
      residuals_(col) = ws->output(k, q) - targets_(k, first + offset + q);
      auto jcol = jt_.col(col);
      jcol.setZero();
      // dy_k/db1_j = W2(k, j) (1 - h_j^2); dy_k/dW1(j, i) = that * x_i.
      auto a = jcol.segment(mlp.b1_offset(), h);
      a = w2.row(k).transpose().cwiseProduct(
          (1.0 - hq.array().square()).matrix());
      Eigen::Map<MatrixXd>(jcol.data(), h, ni).noalias() =
          a * x.col(q).transpose();
      // dy_k/dW2(k, j) = h_j, dy_k/db2_k = 1.
      for (int j = 0; j < h; ++j) jcol(mlp.w2_offset() + j * o + k) = hq(j);
      jcol(mlp.b2_offset() + k) = 1.0;
    }
  }
}

}  // namespace roboemu

// Extremes of a matrix for the emulator tests, written as plain loops: GCC
// 12 with -march=native (AVX-512) warns falsely inside Eigen's vectorised
// min/max reductions.
#ifndef ROBOEMU_CORE_EMULATOR_TEST_EXTREMES_H_
#define ROBOEMU_CORE_EMULATOR_TEST_EXTREMES_H_

#include <algorithm>
#include <cmath>

#include "core/base/eigen.h"

namespace roboemu {

template <typename Combine>
double FoldEntries(const MatrixXd& m, double start, Combine combine) {
  double v = start;
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) v = combine(v, m(i, j));
  }
  return v;
}

inline double MinOf(const MatrixXd& m) {
  return FoldEntries(m, m(0, 0),
                     [](double a, double b) { return std::min(a, b); });
}

inline double MaxOf(const MatrixXd& m) {
  return FoldEntries(m, m(0, 0),
                     [](double a, double b) { return std::max(a, b); });
}

inline double MaxAbsOf(const MatrixXd& m) {
  return FoldEntries(
      m, 0.0, [](double a, double b) { return std::max(a, std::abs(b)); });
}

}  // namespace roboemu

#endif  // ROBOEMU_CORE_EMULATOR_TEST_EXTREMES_H_

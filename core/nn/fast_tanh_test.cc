#include "core/nn/fast_tanh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "gtest/gtest.h"

namespace roboemu {
namespace {

// Returns the largest relative error of TanhInPlace<double> against
// std::tanh over `xs` (laid out as a matrix so both packet and scalar paths
// are exercised).
double MaxRelativeError(const std::vector<double>& xs) {
  MatrixXd m(1, xs.size());
  for (size_t i = 0; i < xs.size(); ++i) m(0, i) = xs[i];
  TanhInPlace<double>(m);
  double worst = 0.0;
  for (size_t i = 0; i < xs.size(); ++i) {
    const double expected = std::tanh(xs[i]);
    const double err =
        expected == 0.0 ? std::fabs(m(0, i))
                        : std::fabs(m(0, i) - expected) / std::fabs(expected);
    worst = std::max(worst, err);
  }
  return worst;
}

// The whole point: the double path runs on SIMD packets.
static_assert(Eigen::internal::functor_traits<FastTanhOp>::PacketAccess,
              "FastTanhOp must vectorise");

TEST(FastTanhTest, MatchesStdTanhOverWideRange) {
  std::vector<double> xs;
  for (double x = -30.0; x <= 30.0; x += 0.000731) xs.push_back(x);
  EXPECT_LT(MaxRelativeError(xs), 1e-15);
}

TEST(FastTanhTest, MatchesNearBranchPoint) {
  std::vector<double> xs;
  for (int i = -1000; i <= 1000; ++i) {
    xs.push_back(0.625 + i * 1e-6);
    xs.push_back(-0.625 - i * 1e-6);
  }
  EXPECT_LT(MaxRelativeError(xs), 1e-15);
}

TEST(FastTanhTest, TinyArgumentsKeepRelativePrecision) {
  std::vector<double> xs;
  for (double x = 1e-300; x < 1e-2; x *= 3.7) {
    xs.push_back(x);
    xs.push_back(-x);
  }
  xs.push_back(0.0);
  EXPECT_LT(MaxRelativeError(xs), 1e-15);
}

TEST(FastTanhTest, LargeArgumentsSaturateToOne) {
  MatrixXd m(1, 12);
  m << 22.0, 40.0, 700.0, 1e10, 1e300, std::numeric_limits<double>::max(),
      -22.0, -40.0, -700.0, -1e10, -1e300, -std::numeric_limits<double>::max();
  TanhInPlace<double>(m);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(m(0, i), 1.0) << i;
  for (int i = 6; i < 12; ++i) EXPECT_EQ(m(0, i), -1.0) << i;
}

TEST(FastTanhTest, IsOdd) {
  MatrixXd pos(1, 500);
  for (int i = 0; i < 500; ++i) pos(0, i) = 0.013 * i;
  MatrixXd neg = -pos;
  TanhInPlace<double>(pos);
  TanhInPlace<double>(neg);
  for (int i = 0; i < 500; ++i) EXPECT_EQ(pos(0, i), -neg(0, i));
}

// A value's tanh has the same bits in a packet, in the scalar tail of a
// matrix and alone: the scalar path runs the packet path on one lane.
TEST(FastTanhTest, SameBitsWhereverTheValueSits) {
  const int n = 37;  // whole packets and a scalar tail
  MatrixXd m(1, n);
  for (int i = 0; i < n; ++i) m(0, i) = -3.0 + 0.173 * i;
  const MatrixXd xs = m;
  MatrixXd reversed = xs.rowwise().reverse();
  TanhInPlace<double>(m);
  TanhInPlace<double>(reversed);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(m(0, i), FastTanhOp()(xs(0, i))) << i;
    EXPECT_EQ(m(0, i), reversed(0, n - 1 - i)) << i;
  }
}

TEST(FastTanhTest, FloatMatchesStdTanh) {
  MatrixX<float> m(1, 3);
  m << -1.0f, 0.0f, 0.5f;
  TanhInPlace<float>(m);
  EXPECT_NEAR(m(0, 0), std::tanh(-1.0f), 1e-6f);
  EXPECT_EQ(m(0, 1), 0.0f);
  EXPECT_NEAR(m(0, 2), std::tanh(0.5f), 1e-6f);
}

// The reciprocal-and-Newton division keeps float tanh within a few float
// ulps of the double tanh, on the SIMD path (a long row) and on the scalar
// tail, from tiny arguments to saturation.
TEST(FastTanhTest, FloatWithinFewUlpsOverWideRange) {
  std::vector<float> xs;
  for (double x = -12.0; x <= 12.0; x += 0.000937) {
    xs.push_back(static_cast<float>(x));
  }
  // Down to the smallest normal floats, where no intermediate may underflow.
  for (float x = 1.2e-38f; x < 1e-2f; x *= 3.7f) {
    xs.push_back(x);
    xs.push_back(-x);
  }
  MatrixX<float> m(1, static_cast<int>(xs.size()));
  for (size_t i = 0; i < xs.size(); ++i) m(0, i) = xs[i];
  TanhInPlace<float>(m);
  double worst = 0.0;
  for (size_t i = 0; i < xs.size(); ++i) {
    const double exact = std::tanh(static_cast<double>(xs[i]));
    const double err = std::fabs(m(0, i) - exact);
    // Relative error, in units of float epsilon (2^-23).
    worst = std::max(worst, err / (std::fabs(exact) * 1.1920929e-7));
  }
  EXPECT_LT(worst, 4.0);
}

}  // namespace
}  // namespace roboemu

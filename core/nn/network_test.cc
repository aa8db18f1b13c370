#include "core/nn/network.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/nn/deep_mlp.h"
#include "core/nn/mlp.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

NetworkWeights RandomNetwork(int in, int hid, int out, uint64_t seed) {
  Rng rng(seed);
  NetworkWeights n;
  n.num_inputs = in;
  n.hidden_units = hid;
  n.num_outputs = out;
  n.weights = InitialMlpWeights(in, hid, out, 1.0, 0.5, rng);
  return n;
}

// The network's Jacobian at `x`, each column checked against central
// differences of its outputs.
MatrixXd CheckedJacobian(const NetworkWeights& n, const VectorXd& x) {
  MatrixXd jacobian;
  NetworkJacobian(n, x, &jacobian);
  EXPECT_EQ(jacobian.cols(), x.size());
  const double h = 1e-6;
  for (int i = 0; i < x.size(); ++i) {
    MatrixXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    MatrixXd yp, ym;
    EvaluateNetwork(n, xp, &yp);
    EvaluateNetwork(n, xm, &ym);
    const VectorXd numeric = (yp - ym) / (2 * h);
    EXPECT_LT((numeric - jacobian.col(i)).norm(),
              1e-7 * std::max(1.0, jacobian.col(i).norm()))
        << "input " << i;
  }
  return jacobian;
}

TEST(NetworkTest, ValidateAcceptsConsistentWeights) {
  EXPECT_TRUE(ValidateNetworkWeights(RandomNetwork(3, 40, 34, 1)).ok());
  EXPECT_EQ(NumNetworkParameters(3, 40, 34), 40 * 3 + 40 + 34 * 40 + 34);
}

TEST(NetworkTest, ValidateRejectsBadWeights) {
  NetworkWeights n = RandomNetwork(3, 4, 2, 1);
  n.weights.conservativeResize(5);
  absl::Status s = ValidateNetworkWeights(n);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "network.weights: size must be 26 for 3-4-2, got 5");
  n = RandomNetwork(3, 4, 2, 1);
  n.weights(7) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValidateNetworkWeights(n).code(),
            absl::StatusCode::kInvalidArgument);
  n = RandomNetwork(3, 4, 2, 1);
  n.hidden_units = 0;
  EXPECT_EQ(ValidateNetworkWeights(n).message(),
            "network.hidden_units: must be >= 1, got 0");
}

TEST(NetworkTest, EvaluateMatchesHandComputed) {
  // 1-1-1: y = 2 tanh(0.5 x + 0.1) - 0.3.
  NetworkWeights n;
  n.num_inputs = n.hidden_units = n.num_outputs = 1;
  n.weights.resize(4);
  n.weights << 0.5, 0.1, 2.0, -0.3;
  MatrixXd x(1, 3);
  x << -1.0, 0.0, 0.7;
  MatrixXd y;
  EvaluateNetwork(n, x, &y);
  ASSERT_EQ(y.rows(), 1);
  ASSERT_EQ(y.cols(), 3);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(y(0, c), 2.0 * std::tanh(0.5 * x(0, c) + 0.1) - 0.3, 1e-15);
  }
}

TEST(NetworkTest, JacobianMatchesFiniteDifferences) {
  const NetworkWeights n = RandomNetwork(6, 40, 34, 3);
  VectorXd x(6);
  x << 0.1, -0.5, 0.9, 0.3, -0.2, 0.0;
  const MatrixXd jacobian = CheckedJacobian(n, x);
  EXPECT_EQ(jacobian.rows(), 34);
}

NetworkWeights RandomDeepNetwork(int in, int hid, int layers, int out,
                                 uint64_t seed) {
  Rng rng(seed);
  NetworkWeights n;
  n.num_inputs = in;
  n.hidden_units = hid;
  n.num_outputs = out;
  n.hidden_layers = layers;
  n.weights = InitialNetworkWeights(in, hid, layers, out, 1.5, 0.5, rng);
  return n;
}

TEST(DeepNetworkTest, ValidateChecksDepthAndSize) {
  EXPECT_TRUE(ValidateNetworkWeights(RandomDeepNetwork(4, 64, 2, 1, 1)).ok());
  EXPECT_EQ(NumNetworkParameters(4, 64, 1, 2), 64 * 5 + 64 * 65 + 65);
  EXPECT_EQ(NumNetworkParameters(3, 40, 34, 1),
            NumNetworkParameters(3, 40, 34));
  NetworkWeights n = RandomDeepNetwork(3, 4, 3, 2, 1);
  n.weights.conservativeResize(5);
  EXPECT_EQ(ValidateNetworkWeights(n).message(),
            "network.weights: size must be 66 for 3-4-4-4-2, got 5");
  n = RandomDeepNetwork(3, 4, 3, 2, 1);
  n.hidden_layers = 5;
  EXPECT_EQ(ValidateNetworkWeights(n).message(),
            "network.hidden_layers: must be in [1, 4], got 5");
  n.hidden_layers = 0;
  EXPECT_EQ(ValidateNetworkWeights(n).code(),
            absl::StatusCode::kInvalidArgument);
  // The same weights read as a shallower network do not fit.
  n = RandomDeepNetwork(3, 4, 2, 2, 1);
  n.hidden_layers = 1;
  EXPECT_EQ(ValidateNetworkWeights(n).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(DeepNetworkTest, EvaluateMatchesHandComputed) {
  // 1-1-1-1: y = 2 tanh(-1.5 tanh(0.5 x + 0.1) + 0.2) - 0.3.
  NetworkWeights n;
  n.num_inputs = n.hidden_units = n.num_outputs = 1;
  n.hidden_layers = 2;
  n.weights.resize(6);
  n.weights << 0.5, 0.1, -1.5, 0.2, 2.0, -0.3;
  ASSERT_TRUE(ValidateNetworkWeights(n).ok());
  MatrixXd x(1, 3);
  x << -1.0, 0.0, 0.7;
  MatrixXd y;
  EvaluateNetwork(n, x, &y);
  ASSERT_EQ(y.rows(), 1);
  ASSERT_EQ(y.cols(), 3);
  for (int c = 0; c < 3; ++c) {
    const double expected =
        2.0 * std::tanh(-1.5 * std::tanh(0.5 * x(0, c) + 0.1) + 0.2) - 0.3;
    EXPECT_NEAR(y(0, c), expected, 1e-15);
  }
}

// More outputs than inputs (the product runs from the inputs' side) and
// fewer, as a per-sensor emulator's one reading (from the outputs' side).
TEST(DeepNetworkTest, JacobianMatchesFiniteDifferences) {
  for (int outputs : {7, 3, 1}) {
    for (int layers : {2, 3, 4}) {
      const NetworkWeights n =
          RandomDeepNetwork(5, 12, layers, outputs, 10 * outputs + layers);
      VectorXd x(5);
      x << 0.1, -0.5, 0.9, 0.3, -0.2;
      SCOPED_TRACE(::testing::Message()
                   << outputs << " outputs, " << layers << " layers");
      const MatrixXd jacobian = CheckedJacobian(n, x);
      EXPECT_EQ(jacobian.rows(), outputs);
      EXPECT_GT(jacobian.norm(), 1e-3);
    }
  }
}

// True if a and b have the same shape and the same bits.
bool SameBits(const MatrixXd& a, const MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

MatrixXd RandomInputs(int rows, int cols, Rng& rng) {
  MatrixXd x(rows, cols);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = Uniform(rng, -1, 1);
  return x;
}

// A column's outputs do not depend on its neighbours: in batches of every
// size, each column has the bits of the same column evaluated alone and
// evaluated at another position (behind three other columns), whatever the
// depth and width.
TEST(NetworkTest, EachColumnIsIndependentOfTheBatch) {
  struct Shape {
    int inputs, hidden, layers, outputs;
  };
  for (const Shape& s :
       {Shape{3, 40, 1, 34}, Shape{6, 7, 1, 34}, Shape{4, 64, 2, 1},
        Shape{8, 13, 3, 3}, Shape{5, 9, 4, 6}, Shape{1, 1, 1, 1}}) {
    const NetworkWeights n =
        RandomDeepNetwork(s.inputs, s.hidden, s.layers, s.outputs, 7);
    Rng rng(11);
    for (int size : {1, 2, 3, 4, 7, 9, 17, 64, 1000}) {
      SCOPED_TRACE(testing::Message()
                   << s.inputs << "-" << s.hidden << "x" << s.layers << "-"
                   << s.outputs << ", batch " << size);
      const MatrixXd x = RandomInputs(s.inputs, size, rng);
      MatrixXd shifted(s.inputs, size + 3);
      shifted << RandomInputs(s.inputs, 3, rng), x;
      MatrixXd y, y_shifted, y_alone;
      EvaluateNetwork(n, x, &y);
      EvaluateNetwork(n, shifted, &y_shifted);
      ASSERT_EQ(y.rows(), s.outputs);
      ASSERT_EQ(y.cols(), size);
      int mismatches = 0;
      for (int c = 0; c < size; ++c) {
        EvaluateNetwork(n, x.col(c), &y_alone);
        mismatches += !SameBits(y.col(c), y_alone);
        mismatches += !SameBits(y.col(c), y_shifted.col(c + 3));
      }
      EXPECT_EQ(mismatches, 0);
    }
  }
}

}  // namespace
}  // namespace roboemu

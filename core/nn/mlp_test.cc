#include "core/nn/mlp.h"

#include <cmath>

#include "gtest/gtest.h"

namespace roboemu {
namespace {

struct Shape {
  int inputs;
  int hidden;
  int outputs;
};

// Random network and patterns; weights large enough to exercise tanh's
// curvature but not saturate it.
void MakeProblem(const Shape& s, int patterns, uint64_t seed, Mlp<double>* mlp,
                 MatrixXd* x, MatrixXd* d) {
  Rng rng(seed);
  mlp->SetParameters(
      InitialMlpWeights(s.inputs, s.hidden, s.outputs, 1.0, 0.5, rng));
  x->resize(s.inputs, patterns);
  d->resize(s.outputs, patterns);
  for (int i = 0; i < x->size(); ++i) x->data()[i] = Uniform(rng, -1, 1);
  for (int i = 0; i < d->size(); ++i) d->data()[i] = Uniform(rng, -1, 1);
}

class MlpGradientTest : public ::testing::TestWithParam<Shape> {};

TEST_P(MlpGradientTest, GradientMatchesFiniteDifferences) {
  const Shape s = GetParam();
  const int patterns = 7;
  Mlp<double> mlp(s.inputs, s.hidden, s.outputs);
  MatrixXd x, d;
  MakeProblem(s, patterns, 42, &mlp, &x, &d);
  Mlp<double>::Workspace ws(mlp, patterns);
  mlp.Gradient(x, d, &ws);
  const VectorXd analytic = ws.gradient;
  const VectorXd base = mlp.parameters();
  // Fourth-order central differences: truncation ~h^4, rounding ~eps E / h.
  const double h = 1e-4;
  auto error_at = [&](int i, double offset) {
    VectorXd p = base;
    p(i) += offset;
    mlp.SetParameters(p);
    return mlp.Error(x, d, &ws);
  };
  double worst = 0.0;
  for (int i = 0; i < mlp.num_parameters(); ++i) {
    const double numeric = (-error_at(i, 2 * h) + 8 * error_at(i, h) -
                            8 * error_at(i, -h) + error_at(i, -2 * h)) /
                           (12 * h);
    const double scale = std::max(1e-3, std::fabs(analytic(i)));
    worst = std::max(worst, std::fabs(numeric - analytic(i)) / scale);
  }
  EXPECT_LT(worst, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Shapes, MlpGradientTest,
                         ::testing::Values(Shape{3, 40, 34}, Shape{6, 40, 34},
                                           Shape{3, 20, 3}, Shape{1, 1, 1},
                                           Shape{2, 3, 1}));

TEST(MlpTest, ForwardMatchesHandComputedNetwork) {
  // 2-2-1: W1 = [[1, 2], [-1, 0.5]], b1 = [0.1, -0.2], W2 = [0.3, -0.7],
  // b2 = 0.05. Layout: W1 column-major, b1, W2, b2.
  Mlp<double> mlp(2, 2, 1);
  VectorXd p(9);
  p << 1.0, -1.0, 2.0, 0.5, 0.1, -0.2, 0.3, -0.7, 0.05;
  mlp.SetParameters(p);
  MatrixXd x(2, 2);
  x << 0.2, -0.5, 0.4, 0.9;
  Mlp<double>::Workspace ws(mlp, 2);
  mlp.Forward(x, &ws);
  for (int c = 0; c < 2; ++c) {
    const double h0 = std::tanh(1.0 * x(0, c) + 2.0 * x(1, c) + 0.1);
    const double h1 = std::tanh(-1.0 * x(0, c) + 0.5 * x(1, c) - 0.2);
    EXPECT_NEAR(ws.output(0, c), 0.3 * h0 - 0.7 * h1 + 0.05, 1e-15);
  }
}

TEST(MlpTest, ErrorIsHalfSumOfSquares) {
  Mlp<double> mlp(1, 1, 2);
  VectorXd p = VectorXd::Zero(mlp.num_parameters());
  p(mlp.b2_offset()) = 0.5;
  p(mlp.b2_offset() + 1) = -0.25;
  mlp.SetParameters(p);
  MatrixXd x(1, 2);
  x << 0.3, -0.3;
  MatrixXd d(2, 2);
  d << 0.0, 1.5, 0.25, -0.25;
  Mlp<double>::Workspace ws(mlp, 2);
  // Outputs are the biases: errors (0.5, -0.5) and (-1, 0).
  EXPECT_DOUBLE_EQ(mlp.Error(x, d, &ws), 0.5 * (0.25 + 0.25 + 1.0 + 0.0));
}

TEST(MlpTest, PackedGradientUnpacksToGradient) {
  // Pre-packed weights and an unpacked packed gradient are Gradient() with
  // the packing moved out: the same arithmetic, so the same bits.
  for (const Shape& s : {Shape{3, 40, 34}, Shape{3, 20, 3}, Shape{2, 3, 1}}) {
    Mlp<double> mlp(s.inputs, s.hidden, s.outputs);
    MatrixXd x, d;
    MakeProblem(s, 19, 11, &mlp, &x, &d);
    Mlp<double>::Workspace ws(mlp, 19);
    const double e = mlp.Gradient(x, d, &ws);
    Mlp<double>::PackedWeights weights(mlp);
    mlp.PackWeights(&weights);
    Mlp<double>::Workspace ws_packed(mlp, 19);
    VectorXd packed(mlp.packed_gradient_size());
    const double e_packed =
        mlp.GradientPacked(x, d, weights, &ws_packed, packed.data());
    VectorXd unpacked(mlp.num_parameters());
    mlp.UnpackGradient(packed.data(), unpacked.data());
    EXPECT_EQ(e_packed, e);
    EXPECT_EQ(unpacked, ws.gradient);
    // The padding slots hold zeros, so the packed vector has the same norm.
    EXPECT_DOUBLE_EQ(packed.squaredNorm(), ws.gradient.squaredNorm());
  }
}

TEST(MlpTest, FloatGradientCloseToDouble) {
  const Shape s{3, 40, 34};
  Mlp<double> mlp_d(s.inputs, s.hidden, s.outputs);
  MatrixXd x, d;
  MakeProblem(s, 50, 7, &mlp_d, &x, &d);
  Mlp<float> mlp_f(s.inputs, s.hidden, s.outputs);
  mlp_f.SetParameters(mlp_d.parameters());
  Mlp<double>::Workspace ws_d(mlp_d, 50);
  Mlp<float>::Workspace ws_f(mlp_f, 50);
  const double e_d = mlp_d.Gradient(x, d, &ws_d);
  const MatrixX<float> xf = x.cast<float>();
  const MatrixX<float> df = d.cast<float>();
  const double e_f = mlp_f.Gradient(xf, df, &ws_f);
  EXPECT_NEAR(e_f, e_d, 1e-4 * e_d);
  EXPECT_LT((ws_f.gradient.cast<double>() - ws_d.gradient).norm(),
            1e-4 * ws_d.gradient.norm());
}

TEST(MlpTest, NguyenWidrowNorms) {
  Rng rng(3);
  const int in = 3, hid = 40, out = 34;
  const double scale = 1.5;
  const VectorXd p = InitialMlpWeights(in, hid, out, scale, 0.1, rng);
  ASSERT_EQ(p.size(), MlpNumParameters(in, hid, out));
  const double beta = 0.7 * std::cbrt(40.0);
  const Eigen::Map<const MatrixXd> w1(p.data(), hid, in);
  for (int j = 0; j < hid; ++j) {
    EXPECT_NEAR(w1.row(j).norm(), scale * beta, 1e-12);
    EXPECT_LE(std::fabs(p(hid * in + j)), scale * beta);
  }
  const VectorXd output = p.tail(out * hid + out);
  EXPECT_LE(output.cwiseAbs().maxCoeff(), 0.1);
  EXPECT_GT(output.cwiseAbs().maxCoeff(), 0.05);  // spread over the range
}

TEST(MlpTest, InitialWeightsReproducibleFromSeed) {
  Rng a(11), b(11), c(12);
  const VectorXd pa = InitialMlpWeights(3, 5, 2, 1.0, 0.1, a);
  const VectorXd pb = InitialMlpWeights(3, 5, 2, 1.0, 0.1, b);
  const VectorXd pc = InitialMlpWeights(3, 5, 2, 1.0, 0.1, c);
  EXPECT_EQ(pa, pb);
  EXPECT_NE(pa, pc);
}

}  // namespace
}  // namespace roboemu

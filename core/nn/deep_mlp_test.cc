#include "core/nn/deep_mlp.h"

#include <cmath>
#include <type_traits>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/nn/batch_gradient.h"
#include "core/nn/mlp.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

struct Shape {
  int inputs, hidden, layers, outputs;
};

PatternSet RandomPatterns(int inputs, int outputs, int count, Rng& rng) {
  PatternSet set;
  set.inputs.resize(inputs, count);
  set.targets.resize(outputs, count);
  for (Eigen::Index i = 0; i < set.inputs.size(); ++i) {
    set.inputs.data()[i] = Uniform(rng, -1, 1);
  }
  for (Eigen::Index i = 0; i < set.targets.size(); ++i) {
    set.targets.data()[i] = Uniform(rng, -0.9, 0.9);
  }
  return set;
}

MatrixXd Augmented(const MatrixXd& x) {
  MatrixXd out(x.rows() + 1, x.cols());
  out.topRows(x.rows()) = x;
  out.row(x.rows()).setOnes();
  return out;
}

// E = 1/2 sum (y - d)^2 by a naive forward pass written from the layout
// (std::tanh, loops), independent of DeepMlp.
double NaiveError(const Shape& s, const VectorXd& w, const PatternSet& set) {
  double e = 0.0;
  for (int p = 0; p < set.size(); ++p) {
    std::vector<double> a(set.inputs.col(p).data(),
                          set.inputs.col(p).data() + s.inputs);
    size_t offset = 0;
    for (int l = 0; l <= s.layers; ++l) {
      const int rows = l == s.layers ? s.outputs : s.hidden;
      const int cols = static_cast<int>(a.size());
      std::vector<double> next(rows);
      for (int r = 0; r < rows; ++r) {
        double z = w(offset + static_cast<size_t>(cols) * rows + r);  // bias
        for (int c = 0; c < cols; ++c) z += w(offset + c * rows + r) * a[c];
        next[r] = l == s.layers ? z : std::tanh(z);
      }
      offset += static_cast<size_t>(rows) * (cols + 1);
      a = next;
    }
    for (int k = 0; k < s.outputs; ++k) {
      const double err = a[k] - set.targets(k, p);
      e += 0.5 * err * err;
    }
  }
  return e;
}

TEST(DeepMlpTest, ParameterCountAndLayout) {
  EXPECT_EQ(DeepNumParameters(3, 40, 1, 34), MlpNumParameters(3, 40, 34));
  EXPECT_EQ(DeepNumParameters(4, 64, 2, 1), 64 * 5 + 64 * 65 + 1 * 65);
  EXPECT_EQ(DeepNumParameters(8, 128, 3, 1), 128 * 9 + 2 * 128 * 129 + 129);
  DeepMlp<double> net(4, 5, 3, 2);
  EXPECT_EQ(net.num_parameters(), DeepNumParameters(4, 5, 3, 2));
  EXPECT_EQ(net.layer_offset(1), 5 * 5);
  EXPECT_EQ(net.layer_offset(2), 5 * 5 + 5 * 6);
  EXPECT_EQ(net.num_hidden_layer_parameters(), 5 * 5 + 2 * 5 * 6);
}

TEST(DeepMlpTest, OneLayerInitialWeightsAreMlpsBitForBit) {
  for (const Shape& s :
       {Shape{3, 40, 1, 34}, Shape{1, 7, 1, 1}, Shape{8, 13, 1, 3}}) {
    for (double scale : {1.0, 2.5}) {
      Rng a(17), b(17);
      const VectorXd mlp =
          InitialMlpWeights(s.inputs, s.hidden, s.outputs, scale, 0.1, a);
      const VectorXd deep = InitialNetworkWeights(s.inputs, s.hidden, 1,
                                                  s.outputs, scale, 0.1, b);
      EXPECT_EQ(mlp, deep);
      EXPECT_EQ(a, b);  // the same Rng draws
    }
  }
}

// Every hidden unit of every layer starts in its active region: each row of
// W_l has norm beta_l * scale, and the output weights are in range.
TEST(DeepMlpTest, InitialWeightsFollowTheRule) {
  const Shape s{4, 16, 3, 2};
  Rng rng(3);
  const double scale = 1.5;
  const VectorXd w = InitialNetworkWeights(s.inputs, s.hidden, s.layers,
                                           s.outputs, scale, 0.2, rng);
  ASSERT_EQ(w.size(), DeepNumParameters(4, 16, 3, 2));
  Eigen::Index offset = 0;
  for (int l = 0; l < s.layers; ++l) {
    const int fan_in = l == 0 ? s.inputs : s.hidden;
    const double beta = 0.7 * std::pow(16.0, 1.0 / fan_in);
    const Eigen::Map<const MatrixXd> layer(w.data() + offset, s.hidden,
                                           fan_in + 1);
    for (int j = 0; j < s.hidden; ++j) {
      EXPECT_NEAR(layer.row(j).head(fan_in).norm(), beta * scale, 1e-12);
      EXPECT_LE(std::abs(layer(j, fan_in)), beta * scale);
    }
    offset += layer.size();
  }
  EXPECT_EQ(w.size() - offset, s.outputs * (s.hidden + 1));
  EXPECT_LE(w.tail(w.size() - offset).cwiseAbs().maxCoeff(), 0.2);
}

TEST(DeepMlpTest, ForwardMatchesNaiveComputation) {
  const Shape s{3, 5, 3, 2};
  Rng rng(4);
  const PatternSet set = RandomPatterns(s.inputs, s.outputs, 11, rng);
  const VectorXd w = InitialNetworkWeights(s.inputs, s.hidden, s.layers,
                                           s.outputs, 1.3, 0.5, rng);
  DeepMlp<double> net(s.inputs, s.hidden, s.layers, s.outputs);
  net.SetParameters(w);
  DeepMlp<double>::Workspace ws(net, 16);
  const MatrixXd aug = Augmented(set.inputs);
  const double error = net.Error(aug, set.targets, &ws);
  const double naive = NaiveError(s, w, set);
  EXPECT_NEAR(error, naive, 1e-13 * naive);
  // One pattern at a time gives the same errors.
  double sum = 0.0;
  for (int p = 0; p < set.size(); ++p) {
    sum += net.Error(aug.col(p), set.targets.col(p), &ws);
  }
  EXPECT_NEAR(sum, naive, 1e-13 * naive);
}

// Back-propagation against central finite differences of E.
TEST(DeepMlpTest, GradientMatchesFiniteDifferences) {
  for (const Shape& s :
       {Shape{2, 5, 2, 3}, Shape{3, 4, 3, 2}, Shape{1, 6, 2, 1},
        Shape{4, 7, 3, 4}, Shape{5, 3, 4, 2}}) {
    Rng rng(100 + s.inputs);
    const PatternSet set = RandomPatterns(s.inputs, s.outputs, 13, rng);
    VectorXd w = InitialNetworkWeights(s.inputs, s.hidden, s.layers, s.outputs,
                                       1.5, 0.8, rng);
    DeepMlp<double> net(s.inputs, s.hidden, s.layers, s.outputs);
    net.SetParameters(w);
    DeepMlp<double>::Workspace ws(net, 13);
    VectorXd gradient(net.num_parameters());
    const MatrixXd aug = Augmented(set.inputs);
    const double e = net.Gradient(aug, set.targets, &ws, gradient.data());
    EXPECT_NEAR(e, NaiveError(s, w, set), 1e-12 * e);
    VectorXd numeric(net.num_parameters());
    const double step = 1e-5;
    for (int i = 0; i < net.num_parameters(); ++i) {
      const double saved = w(i);
      w(i) = saved + step;
      net.SetParameters(w);
      const double up = net.Error(aug, set.targets, &ws);
      w(i) = saved - step;
      net.SetParameters(w);
      const double down = net.Error(aug, set.targets, &ws);
      w(i) = saved;
      numeric(i) = (up - down) / (2 * step);
    }
    const double relative =
        (gradient - numeric).norm() / std::max(gradient.norm(), 1e-300);
    EXPECT_LT(relative, 1e-6)
        << s.inputs << "-" << s.hidden << "x" << s.layers << "-" << s.outputs;
    EXPECT_GT(gradient.norm(), 1e-3);  // not trivially zero
  }
}

// With one hidden layer DeepMlp computes what Mlp computes (to rounding:
// different kernels).
TEST(DeepMlpTest, OneLayerAgreesWithMlp) {
  Rng rng(8);
  const PatternSet set = RandomPatterns(3, 4, 20, rng);
  const VectorXd w = InitialMlpWeights(3, 9, 4, 1.0, 0.5, rng);
  DeepMlp<double> deep(3, 9, 1, 4);
  Mlp<double> mlp(3, 9, 4);
  deep.SetParameters(w);
  mlp.SetParameters(w);
  DeepMlp<double>::Workspace dws(deep, 20);
  Mlp<double>::Workspace mws(mlp, 20);
  const MatrixXd aug = Augmented(set.inputs);
  VectorXd dg(deep.num_parameters());
  const double de = deep.Gradient(aug, set.targets, &dws, dg.data());
  const double me = mlp.Gradient(aug, set.targets, &mws);
  EXPECT_NEAR(de, me, 1e-13 * me);
  EXPECT_LT((dg - mws.gradient).norm(), 1e-12 * mws.gradient.norm());
}

template <typename Scalar>
void ExpectBitIdenticalAcrossThreads() {
  const Shape s{4, 24, 3, 2};
  Rng rng(21);
  const PatternSet set = RandomPatterns(s.inputs, s.outputs, 1000, rng);
  const VectorXd w = InitialNetworkWeights(s.inputs, s.hidden, s.layers,
                                           s.outputs, 1.0, 0.3, rng);
  DeepMlp<Scalar> net(s.inputs, s.hidden, s.layers, s.outputs);
  net.SetParameters(w);
  ThreadPool one(1), two(2), eight(8);
  std::vector<VectorXd> gradients;
  std::vector<double> errors, forward_errors;
  for (ThreadPool* pool :
       {static_cast<ThreadPool*>(nullptr), &one, &two, &eight}) {
    BatchGradient<DeepMlp<Scalar>> batch(net, set, 64, pool);
    VectorXd g(net.num_parameters());
    errors.push_back(batch.Compute(net, 0, set.size(), &g));
    gradients.push_back(g);
    forward_errors.push_back(batch.Error(net));
    // A mini-batch too.
    VectorXd part(net.num_parameters());
    batch.Compute(net, 100, 650, &part);
    gradients.push_back(part);
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    EXPECT_EQ(errors[i], errors[0]) << i;
    EXPECT_EQ(forward_errors[i], forward_errors[0]) << i;
    EXPECT_EQ(gradients[2 * i], gradients[0]) << i;
    EXPECT_EQ(gradients[2 * i + 1], gradients[1]) << i;
  }
  // The chunked sum is the whole-set gradient (to rounding).
  DeepMlp<double> exact(s.inputs, s.hidden, s.layers, s.outputs);
  exact.SetParameters(w);
  DeepMlp<double>::Workspace ws(exact, set.size());
  VectorXd whole(exact.num_parameters());
  exact.Gradient(Augmented(set.inputs), set.targets, &ws, whole.data());
  const double tolerance = std::is_same_v<Scalar, float> ? 1e-4 : 1e-12;
  EXPECT_LT((gradients[0] - whole).norm(), tolerance * whole.norm());
}

TEST(DeepBatchGradientTest, FloatBitIdenticalWith1To8Threads) {
  ExpectBitIdenticalAcrossThreads<float>();
}

TEST(DeepBatchGradientTest, DoubleBitIdenticalWith1To8Threads) {
  ExpectBitIdenticalAcrossThreads<double>();
}

TEST(DeepBatchGradientTest, OutputsMatchForward) {
  const Shape s{2, 6, 2, 3};
  Rng rng(5);
  const PatternSet set = RandomPatterns(s.inputs, s.outputs, 70, rng);
  const VectorXd w = InitialNetworkWeights(s.inputs, s.hidden, s.layers,
                                           s.outputs, 1.0, 0.5, rng);
  DeepMlp<double> net(s.inputs, s.hidden, s.layers, s.outputs);
  net.SetParameters(w);
  ThreadPool pool(3);
  BatchGradient<DeepMlp<double>> batch(net, set, 16, &pool);
  MatrixXd outputs;
  batch.Outputs(net, &outputs);
  ASSERT_EQ(outputs.rows(), 3);
  ASSERT_EQ(outputs.cols(), 70);
  const double e = 0.5 * (outputs - set.targets).squaredNorm();
  EXPECT_NEAR(e, NaiveError(s, w, set), 1e-12 * e);
}

}  // namespace
}  // namespace roboemu

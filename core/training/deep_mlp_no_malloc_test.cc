// Proves the deep-network training cycle (per-chunk forward + backward, chunk
// sums, the gradient-descent and Adam updates) allocates nothing through
// Eigen once its workspaces exist, at the per-sensor shapes it is used for.
// The define must precede every Eigen include; the code under test is
// header-only templates, instantiated here.
#define EIGEN_RUNTIME_NO_MALLOC
// Release builds define NDEBUG, which silences eigen_assert and with it the
// malloc guard: make the guard abort regardless.
#include <cstdio>
#include <cstdlib>
#define eigen_assert(x)                                         \
  do {                                                          \
    if (!(x)) {                                                 \
      std::fprintf(stderr, "Eigen assertion failed: %s\n", #x); \
      std::abort();                                             \
    }                                                           \
  } while (false)

#include <cmath>

#include "core/nn/batch_gradient.h"
#include "core/nn/deep_mlp.h"
#include "core/nn/pattern_source.h"
#include "core/training/optimizer.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

PatternSet MakePatterns(int inputs, int outputs, int count, Rng& rng) {
  PatternSet set;
  set.inputs.resize(inputs, count);
  set.targets.resize(outputs, count);
  for (int i = 0; i < set.inputs.size(); ++i) {
    set.inputs.data()[i] = Uniform(rng, -1, 1);
  }
  for (int i = 0; i < set.targets.size(); ++i) {
    set.targets.data()[i] = 0.5 * std::sin(3 * set.inputs.data()[i % inputs]);
  }
  return set;
}

template <typename Scalar>
void RunCyclesWithoutMalloc(int inputs, int hidden, int layers, int outputs,
                            int chunk_size) {
  Rng rng(9);
  const int patterns = 1000;
  const PatternSet set = MakePatterns(inputs, outputs, patterns, rng);
  DeepMlp<Scalar> net(inputs, hidden, layers, outputs);
  // Last chunk partial.
  BatchGradient<DeepMlp<Scalar>> batch(net, set, chunk_size, nullptr);
  VectorXd weights =
      InitialNetworkWeights(inputs, hidden, layers, outputs, 1.0, 0.1, rng);
  const int n = net.num_parameters();
  VectorXd gradient(n);
  VectorXd step(n);
  GradientDescentState gd;
  gd.rate_hidden = 0.05;
  gd.rate_output = 0.05;
  gd.velocity = VectorXd::Zero(n);
  AdamState adam;
  adam.m = VectorXd::Zero(n);
  adam.v = VectorXd::Zero(n);
  TrainingOptions options;

  Eigen::internal::set_is_malloc_allowed(false);
  double first_error = 0.0, last_error = 0.0;
  for (int cycle = 0; cycle < 3; ++cycle) {
    net.SetParameters(weights);
    last_error = batch.Compute(net, 0, patterns, &gradient);
    if (cycle == 0) first_error = last_error;
    gradient /= static_cast<double>(patterns);
    GradientDescentStep(gd, 0.5, net.num_hidden_layer_parameters(), gradient,
                        step);
    weights += step;
    gd.velocity = step;
  }
  for (int cycle = 0; cycle < 3; ++cycle) {
    net.SetParameters(weights);
    batch.Compute(net, 100, 700, &gradient);  // a mini-batch
    gradient /= 600.0;
    AdamUpdate(options, 1e-3, gradient, &adam, weights);
  }
  net.SetParameters(weights);
  const double error = batch.Error(net);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(std::isfinite(error));
  EXPECT_LT(last_error, first_error);  // it did train
}

TEST(DeepMlpNoMallocTest, FloatPerSensorShapesAllocateNothing) {
  RunCyclesWithoutMalloc<float>(4, 64, 2, 1, 256);
  RunCyclesWithoutMalloc<float>(8, 128, 2, 1, 256);
  RunCyclesWithoutMalloc<float>(3, 40, 3, 34, 256);
}

TEST(DeepMlpNoMallocTest, DoubleAllocatesNothing) {
  RunCyclesWithoutMalloc<double>(4, 64, 2, 1, 256);
  RunCyclesWithoutMalloc<double>(3, 20, 4, 5, 100);
}

// The guard itself works: an allocation in the forbidden region aborts.
TEST(DeepMlpNoMallocDeathTest, GuardCatchesAllocation) {
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        MatrixXd m(100, 100);
        m.setZero();
      },
      "malloc");
}

}  // namespace
}  // namespace roboemu

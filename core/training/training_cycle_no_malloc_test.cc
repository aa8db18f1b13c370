// Proves the batch training cycle (per-chunk forward + backward, chunk sums,
// the gradient-descent and Adam updates) allocates nothing through Eigen
// once its workspaces exist, for one-hidden-layer and deep networks at the
// shapes they are used for. The define must precede every Eigen include; the
// code under test is header-only templates, instantiated here.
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
#include <utility>

#include "core/nn/batch_gradient.h"
#include "core/nn/deep_mlp.h"
#include "core/nn/mlp.h"
#include "core/nn/pattern_source.h"
#include "core/training/optimizer.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

constexpr int kPatterns = 1000;

// Inputs uniform in [-1, 1]; targets uniform too, or a smooth function of
// the inputs that a deep network can start to learn in three cycles.
PatternSet MakePatterns(int inputs, int outputs, bool smooth_targets,
                        Rng& rng) {
  PatternSet set;
  set.inputs.resize(inputs, kPatterns);
  set.targets.resize(outputs, kPatterns);
  for (int i = 0; i < set.inputs.size(); ++i) {
    set.inputs.data()[i] = Uniform(rng, -1, 1);
  }
  for (int i = 0; i < set.targets.size(); ++i) {
    set.targets.data()[i] =
        smooth_targets ? 0.5 * std::sin(3 * set.inputs.data()[i % inputs])
                       : Uniform(rng, -1, 1);
  }
  return set;
}

// `full_cycles` full-batch gradient-descent steps, then three Adam steps on
// a mini-batch, with malloc forbidden throughout; the error must fall.
template <typename Network>
void RunCyclesWithoutMalloc(Network& net, const PatternSet& set,
                            VectorXd weights, int chunk_size, int full_cycles,
                            double rate_hidden) {
  // Last chunk partial.
  BatchGradient<Network> batch(net, set, chunk_size, nullptr);
  const int n = net.num_parameters();
  VectorXd gradient(n);
  VectorXd step(n);
  GradientDescentState gd;
  gd.rate_hidden = rate_hidden;
  gd.rate_output = 0.05;
  gd.velocity = VectorXd::Zero(n);
  AdamState adam;
  adam.m = VectorXd::Zero(n);
  adam.v = VectorXd::Zero(n);
  TrainingOptions options;

  Eigen::internal::set_is_malloc_allowed(false);
  double first_error = 0.0, last_error = 0.0;
  for (int cycle = 0; cycle < full_cycles; ++cycle) {
    net.SetParameters(weights);
    last_error = batch.Compute(net, 0, kPatterns, &gradient);
    if (cycle == 0) first_error = last_error;
    gradient /= static_cast<double>(kPatterns);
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

// The seed's 3-40-34 shape, chunks of 256.
template <typename Scalar>
void RunMlpCycles() {
  Rng rng(9);
  const int inputs = 3, hidden = 40, outputs = 34;
  const PatternSet set = MakePatterns(inputs, outputs, false, rng);
  Mlp<Scalar> mlp(inputs, hidden, outputs);
  VectorXd weights = InitialMlpWeights(inputs, hidden, outputs, 1.0, 0.1, rng);
  RunCyclesWithoutMalloc(mlp, set, std::move(weights), 256, 5, 0.1);
}

template <typename Scalar>
void RunDeepCycles(int inputs, int hidden, int layers, int outputs,
                   int chunk_size) {
  Rng rng(9);
  const PatternSet set = MakePatterns(inputs, outputs, true, rng);
  DeepMlp<Scalar> net(inputs, hidden, layers, outputs);
  VectorXd weights =
      InitialNetworkWeights(inputs, hidden, layers, outputs, 1.0, 0.1, rng);
  RunCyclesWithoutMalloc(net, set, std::move(weights), chunk_size, 3, 0.05);
}

TEST(BatchGradientNoMallocTest, FloatCycleAllocatesNothing) {
  RunMlpCycles<float>();
}

TEST(BatchGradientNoMallocTest, DoubleCycleAllocatesNothing) {
  RunMlpCycles<double>();
}

TEST(DeepMlpNoMallocTest, FloatPerSensorShapesAllocateNothing) {
  RunDeepCycles<float>(4, 64, 2, 1, 256);
  RunDeepCycles<float>(8, 128, 2, 1, 256);
  RunDeepCycles<float>(3, 40, 3, 34, 256);
}

TEST(DeepMlpNoMallocTest, DoubleAllocatesNothing) {
  RunDeepCycles<double>(4, 64, 2, 1, 256);
  RunDeepCycles<double>(3, 20, 4, 5, 100);
}

// The guard itself works: an allocation in the forbidden region aborts.
TEST(TrainingCycleNoMallocDeathTest, GuardCatchesAllocation) {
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

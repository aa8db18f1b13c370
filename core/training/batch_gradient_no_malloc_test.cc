// Proves the batch training cycle (per-chunk forward + backward, chunk sums,
// the gradient-descent and Adam updates) allocates nothing through Eigen
// once its workspaces exist. The define must precede every Eigen
// include; the code under test is header-only templates, instantiated here.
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
#include "core/nn/mlp.h"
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
    set.targets.data()[i] = Uniform(rng, -1, 1);
  }
  return set;
}

template <typename Scalar>
void RunCyclesWithoutMalloc() {
  Rng rng(9);
  const int inputs = 3, hidden = 40, outputs = 34, patterns = 1000;
  const PatternSet set = MakePatterns(inputs, outputs, patterns, rng);
  Mlp<Scalar> mlp(inputs, hidden, outputs);
  BatchGradient<Mlp<Scalar>> batch(mlp, set, 256,
                                   nullptr);  // last chunk partial
  VectorXd weights = InitialMlpWeights(inputs, hidden, outputs, 1.0, 0.1, rng);
  VectorXd gradient(mlp.num_parameters());
  VectorXd step(mlp.num_parameters());
  GradientDescentState gd;
  gd.rate_hidden = 0.1;
  gd.rate_output = 0.05;
  gd.velocity = VectorXd::Zero(mlp.num_parameters());
  AdamState adam;
  adam.m = VectorXd::Zero(mlp.num_parameters());
  adam.v = VectorXd::Zero(mlp.num_parameters());
  TrainingOptions options;

  Eigen::internal::set_is_malloc_allowed(false);
  double first_error = 0.0, last_error = 0.0;
  for (int cycle = 0; cycle < 5; ++cycle) {
    mlp.SetParameters(weights);
    last_error = batch.Compute(mlp, 0, patterns, &gradient);
    if (cycle == 0) first_error = last_error;
    gradient /= static_cast<double>(patterns);
    GradientDescentStep(gd, 0.5, mlp.num_hidden_layer_parameters(), gradient,
                        step);
    weights += step;
    gd.velocity = step;
  }
  for (int cycle = 0; cycle < 3; ++cycle) {
    mlp.SetParameters(weights);
    batch.Compute(mlp, 100, 700, &gradient);  // a mini-batch
    gradient /= 600.0;
    AdamUpdate(options, 1e-3, gradient, &adam, weights);
  }
  mlp.SetParameters(weights);
  const double error = batch.Error(mlp);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(std::isfinite(error));
  EXPECT_LT(last_error, first_error);  // it did train
}

TEST(BatchGradientNoMallocTest, FloatCycleAllocatesNothing) {
  RunCyclesWithoutMalloc<float>();
}

TEST(BatchGradientNoMallocTest, DoubleCycleAllocatesNothing) {
  RunCyclesWithoutMalloc<double>();
}

// The guard itself works: an allocation in the forbidden region aborts.
TEST(BatchGradientNoMallocDeathTest, GuardCatchesAllocation) {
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

#include "core/batch_gradient.h"

#include "core/mlp.h"
#include "core/thread_pool.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

PatternSet MakePatterns(int count, Rng& rng) {
  PatternSet set;
  set.inputs.resize(3, count);
  set.targets.resize(5, count);
  for (int i = 0; i < set.inputs.size(); ++i) {
    set.inputs.data()[i] = Uniform(rng, -1, 1);
  }
  for (int i = 0; i < set.targets.size(); ++i) {
    set.targets.data()[i] = Uniform(rng, -1, 1);
  }
  return set;
}

TEST(BatchGradientTest, EqualsOnePassOverAllPatterns) {
  Rng rng(1);
  const PatternSet set = MakePatterns(101, rng);
  Mlp<double> mlp(3, 7, 5);
  mlp.SetParameters(InitialMlpWeights(3, 7, 5, 1.0, 0.3, rng));
  BatchGradient<double> batch(mlp, set, 10, nullptr);
  EXPECT_EQ(batch.NumChunks(0, 101), 11);
  VectorXd gradient(mlp.num_parameters());
  const double e = batch.Compute(mlp, 0, 101, &gradient);
  Mlp<double>::Workspace ws(mlp, 101);
  const double e_all = mlp.Gradient(set.inputs, set.targets, &ws);
  EXPECT_NEAR(e, e_all, 1e-12 * e_all);
  EXPECT_LT((gradient - ws.gradient).norm(), 1e-12 * ws.gradient.norm());
  EXPECT_NEAR(batch.Error(mlp), e_all, 1e-12 * e_all);
  // A sub-range is the pass over those patterns alone.
  const double e_sub = batch.Compute(mlp, 20, 55, &gradient);
  Mlp<double>::Workspace ws_sub(mlp, 35);
  const double e_sub_ref = mlp.Gradient(set.inputs.middleCols(20, 35),
                                        set.targets.middleCols(20, 35),
                                        &ws_sub);
  EXPECT_NEAR(e_sub, e_sub_ref, 1e-12 * e_sub_ref);
  EXPECT_LT((gradient - ws_sub.gradient).norm(),
            1e-12 * ws_sub.gradient.norm());
}

TEST(BatchGradientTest, BitIdenticalWithAnyPool) {
  Rng rng(2);
  const PatternSet set = MakePatterns(1000, rng);
  Mlp<float> mlp(3, 40, 5);
  mlp.SetParameters(InitialMlpWeights(3, 40, 5, 1.0, 0.3, rng));
  BatchGradient<float> reference(mlp, set, 64, nullptr);
  VectorXd g0(mlp.num_parameters()), g(mlp.num_parameters());
  const double e0 = reference.Compute(mlp, 0, 1000, &g0);
  MatrixXd out0, out;
  reference.Outputs(mlp, &out0);
  for (int threads : {1, 2, 8}) {
    ThreadPool pool(threads);
    BatchGradient<float> batch(mlp, set, 64, &pool);
    for (int rep = 0; rep < 3; ++rep) {
      const double e = batch.Compute(mlp, 0, 1000, &g);
      EXPECT_EQ(e, e0) << threads;
      EXPECT_EQ(g, g0) << threads;
    }
    batch.Outputs(mlp, &out);
    EXPECT_EQ(out, out0);
    EXPECT_EQ(batch.Error(mlp), reference.Error(mlp));
  }
}

}  // namespace
}  // namespace roboemu

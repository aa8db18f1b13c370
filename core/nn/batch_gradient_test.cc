#include "core/nn/batch_gradient.h"

#include <algorithm>
#include <utility>

#include "core/base/thread_pool.h"
#include "core/nn/deep_mlp.h"
#include "core/nn/mlp.h"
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
  BatchGradient<Mlp<double>> batch(mlp, set, 10, nullptr);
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
  const double e_sub_ref = mlp.Gradient(
      set.inputs.middleCols(20, 35), set.targets.middleCols(20, 35), &ws_sub);
  EXPECT_NEAR(e_sub, e_sub_ref, 1e-12 * e_sub_ref);
  EXPECT_LT((gradient - ws_sub.gradient).norm(),
            1e-12 * ws_sub.gradient.norm());
}

TEST(BatchGradientTest, BitIdenticalWithAnyPool) {
  Rng rng(2);
  const PatternSet set = MakePatterns(1000, rng);
  Mlp<float> mlp(3, 40, 5);
  mlp.SetParameters(InitialMlpWeights(3, 40, 5, 1.0, 0.3, rng));
  BatchGradient<Mlp<float>> reference(mlp, set, 64, nullptr);
  VectorXd g0(mlp.num_parameters()), g(mlp.num_parameters());
  const double e0 = reference.Compute(mlp, 0, 1000, &g0);
  MatrixXd out0, out;
  reference.Outputs(mlp, &out0);
  for (int threads : {1, 2, 8}) {
    ThreadPool pool(threads);
    BatchGradient<Mlp<float>> batch(mlp, set, 64, &pool);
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

// The documented summation tree, worked independently: each chunk's float
// gradient from the network's own Gradient(), summed in double in chunk
// order within groups of kChunksPerGroup consecutive chunks, then the group
// sums in order.
template <typename Network>
void TreeSum(const Network& net, const BatchGradient<Network>& batch, int begin,
             int end, double* e, VectorXd* gradient) {
  const int chunk = batch.chunk_size();
  const int group = BatchGradient<Network>::kChunksPerGroup * chunk;
  typename Network::Workspace ws(net, chunk);
  VectorX<float> chunk_gradient(net.num_parameters());
  *e = 0.0;
  gradient->setZero(net.num_parameters());
  for (int g = begin; g < end; g += group) {
    double group_e = 0.0;
    VectorXd group_gradient = VectorXd::Zero(net.num_parameters());
    for (int first = g; first < std::min(g + group, end); first += chunk) {
      const int n = std::min(chunk, end - first);
      const double chunk_e = net.Gradient(batch.inputs().middleCols(first, n),
                                          batch.targets().middleCols(first, n),
                                          &ws, chunk_gradient.data());
      if (first == g) {
        group_e = chunk_e;
        group_gradient = chunk_gradient.cast<double>();
      } else {
        group_e += chunk_e;
        group_gradient += chunk_gradient.cast<double>();
      }
    }
    *e += group_e;
    *gradient += group_gradient;
  }
}

// Compute() over the whole set and over a sub-range, serial and on a pool,
// equals TreeSum() bit for bit.
template <typename Network>
void ExpectTreeSums(const Network& net, const PatternSet& set) {
  // 37-pattern chunks: 28 chunks, so the last group is partial and so is
  // the last chunk.
  BatchGradient<Network> serial(net, set, 37, nullptr);
  ThreadPool pool(3);
  BatchGradient<Network> parallel(net, set, 37, &pool);
  VectorXd g(net.num_parameters()), g_ref;
  double e_ref = 0.0;
  for (const auto& [begin, end] : {std::pair{0, 1000}, std::pair{100, 950}}) {
    TreeSum(net, serial, begin, end, &e_ref, &g_ref);
    for (BatchGradient<Network>* batch : {&serial, &parallel}) {
      EXPECT_EQ(batch->Compute(net, begin, end, &g), e_ref) << begin;
      EXPECT_EQ(g, g_ref) << begin;
    }
  }
}

TEST(BatchGradientTest, SumsChunksAlongTheFixedTree) {
  Rng rng(3);
  const PatternSet set = MakePatterns(1000, rng);
  Mlp<float> mlp(3, 40, 5);
  mlp.SetParameters(InitialMlpWeights(3, 40, 5, 1.0, 0.3, rng));
  ExpectTreeSums(mlp, set);
}

// Multi-layer networks go through the same evaluator and the same tree.
TEST(BatchGradientTest, DeepNetworkSumsChunksAlongTheSameTree) {
  Rng rng(4);
  const PatternSet set = MakePatterns(1000, rng);
  DeepMlp<float> net(3, 16, 3, 5);
  net.SetParameters(InitialNetworkWeights(3, 16, 3, 5, 1.0, 0.3, rng));
  ExpectTreeSums(net, set);
}

}  // namespace
}  // namespace roboemu

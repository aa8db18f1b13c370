// The trainer's saved weights evaluate as its own forward pass did.
#include <cmath>
#include <utility>

#include "core/base/random.h"
#include "core/nn/mlp.h"
#include "core/nn/network.h"
#include "core/nn/pattern_source.h"
#include "core/training/test_sources.h"
#include "core/training/trainer.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

// Trains a small double-precision run on ProductSource, `hidden_layers` of
// 6 units, into *r; the weights it saves must be valid.
void TrainSmall(int hidden_layers, TrainingOptions* o, TrainingResult* r) {
  o->precision = Precision::kDouble;
  o->hidden_units = 6;
  o->hidden_layers = hidden_layers;
  o->training_patterns = 100;
  o->test_patterns = 50;
  o->max_cycles = 50;
  absl::StatusOr<TrainingResult> result =
      Train(ProductSource(), *o, nullptr, nullptr, nullptr);
  ASSERT_TRUE(result.ok()) << result.status();
  *r = *std::move(result);
  ASSERT_TRUE(ValidateNetworkWeights(r->network).ok());
}

TEST(NetworkTest, TrainedWeightsRoundTripExactly) {
  ProductSource source;
  TrainingOptions o;
  TrainingResult r;
  ASSERT_NO_FATAL_FAILURE(TrainSmall(1, &o, &r));
  const NetworkWeights& saved = r.network;  // the saved form
  Rng rng(77);
  PatternSet queries;
  source.Draw(300, rng, &queries);
  Mlp<double> mlp(2, 6, 2);
  mlp.SetParameters(saved.weights);
  Mlp<double>::Workspace ws(mlp, 300);
  mlp.Forward(queries.inputs, &ws);
  MatrixXd outputs;
  EvaluateNetwork(saved, queries.inputs, &outputs);
  // The trainer's forward-only pass runs Eigen's products: equal to
  // rounding (core/nn/network.h).
  ASSERT_EQ(outputs.rows(), 2);
  ASSERT_EQ(outputs.cols(), 300);
  EXPECT_LE((outputs - ws.output).cwiseAbs().maxCoeff(),
            1e-12 * ws.output.cwiseAbs().maxCoeff());
  // Its gradient pass runs EvaluateNetwork's kernels: with those outputs as
  // targets every error is exactly zero.
  EXPECT_EQ(mlp.Gradient(queries.inputs, outputs, &ws), 0.0);
  EXPECT_TRUE(ws.gradient.isZero(0.0));
}

TEST(DeepNetworkTest, TrainedDeepWeightsEvaluateAsInTraining) {
  ProductSource source;
  TrainingOptions o;
  TrainingResult r;
  ASSERT_NO_FATAL_FAILURE(TrainSmall(2, &o, &r));
  // The reported test error is that of EvaluateNetwork on the test set.
  Rng rng(o.seed);
  PatternSet train, test;
  source.Draw(o.training_patterns, rng, &train);
  source.Draw(o.test_patterns, rng, &test);
  MatrixXd outputs;
  EvaluateNetwork(r.network, test.inputs, &outputs);
  const double rms = 100.0 * std::sqrt((outputs - test.targets).squaredNorm() /
                                       static_cast<double>(outputs.size()));
  EXPECT_NEAR(rms, r.test_rms_pct, 1e-12 * rms);
}

}  // namespace
}  // namespace roboemu

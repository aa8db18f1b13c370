#include "core/training/trainer.h"

#include <atomic>
#include <cmath>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/nn/network.h"
#include "core/training/metrics.h"
#include "core/training/test_sources.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

TrainingOptions SmallOptions() {
  TrainingOptions o;
  o.hidden_units = 8;
  o.training_patterns = 200;
  o.test_patterns = 100;
  o.chunk_size = 32;
  o.max_cycles = 200;
  o.learning_rate_hidden = 0.5;
  o.learning_rate_output = 0.5;
  o.seed = 5;
  return o;
}

TrainingResult MustTrain(const PatternSource& source, const TrainingOptions& o,
                         ThreadPool* pool = nullptr,
                         const ProgressCallback& progress = nullptr,
                         const std::atomic<bool>* stop = nullptr) {
  absl::StatusOr<TrainingResult> result =
      Train(source, o, pool, progress, stop);
  EXPECT_TRUE(result.ok()) << result.status();
  return result.ok() ? *std::move(result) : TrainingResult();
}

// The constant-predictor baseline on the job's own test set.
double BaselineRms(const PatternSource& source, const TrainingOptions& o) {
  Rng rng(o.seed);
  PatternSet train, test;
  source.Draw(o.training_patterns, rng, &train);
  source.Draw(o.test_patterns, rng, &test);
  return ConstantPredictorRmsPct(train.targets, test.targets);
}

TEST(TrainerOptionsTest, DefaultsAreValid) {
  EXPECT_TRUE(ValidateTrainingOptions(TrainingOptions()).ok());
}

TEST(TrainerOptionsTest, MessagesNameFieldRuleAndValue) {
  TrainingOptions o;
  o.hidden_units = 0;
  EXPECT_EQ(ValidateTrainingOptions(o).message(),
            "training.hidden_units: must be in [1, 4096], got 0");
  EXPECT_EQ(ValidateTrainingOptions(o).code(),
            absl::StatusCode::kInvalidArgument);
  o = TrainingOptions();
  o.momentum = 1.0;
  EXPECT_EQ(ValidateTrainingOptions(o).message(),
            "training.momentum: must be in [0, 1), got 1");
  o = TrainingOptions();
  o.learning_rate_hidden = -0.1;
  EXPECT_EQ(ValidateTrainingOptions(o).message(),
            "training.learning_rate_hidden: must be >= 0, got -0.1");
  o = TrainingOptions();
  o.chunk_size = 0;
  EXPECT_FALSE(ValidateTrainingOptions(o).ok());
  o = TrainingOptions();
  o.adam_minibatches = o.training_patterns + 1;
  EXPECT_FALSE(ValidateTrainingOptions(o).ok());
  o = TrainingOptions();
  o.max_seconds = std::nan("");
  EXPECT_FALSE(ValidateTrainingOptions(o).ok());
  o = TrainingOptions();
  o.rate_decrease = 0.0;
  EXPECT_FALSE(ValidateTrainingOptions(o).ok());
}

TEST(TrainerTest, TrainRejectsBadOptions) {
  SmoothSource source;
  TrainingOptions o = SmallOptions();
  o.report_every = 0;
  EXPECT_EQ(Train(source, o, nullptr, nullptr, nullptr).status().code(),
            absl::StatusCode::kInvalidArgument);
}

// Every algorithm learns the smooth function well below the baseline, and
// the result holds the best weights of the curve.
TEST(TrainerTest, EveryAlgorithmLearns) {
  SmoothSource source;
  const double baseline = BaselineRms(source, SmallOptions());
  for (Algorithm a :
       {Algorithm::kOnlineFresh, Algorithm::kOnlineCycled, Algorithm::kBatch,
        Algorithm::kRprop, Algorithm::kAdam, Algorithm::kLevenbergMarquardt}) {
    TrainingOptions o = SmallOptions();
    o.algorithm = a;
    if (a == Algorithm::kOnlineFresh || a == Algorithm::kOnlineCycled) {
      o.learning_rate_hidden = o.learning_rate_output = 0.05;
      o.max_cycles = 100;
    }
    if (a == Algorithm::kAdam) o.adam_learning_rate = 0.01;
    if (a == Algorithm::kLevenbergMarquardt) o.max_cycles = 30;
    const TrainingResult r = MustTrain(source, o);
    EXPECT_LT(r.test_rms_pct, 0.3 * baseline) << static_cast<int>(a);
    EXPECT_EQ(r.cycles, o.max_cycles);
    EXPECT_EQ(r.stop_reason, StopReason::kMaxCycles);
    ASSERT_EQ(r.curve.size(), static_cast<size_t>(o.max_cycles));
    double min_rms = r.curve[0].train_rms_pct;
    for (const CycleReport& c : r.curve) {
      min_rms = std::min(min_rms, c.train_rms_pct);
    }
    EXPECT_LE(r.train_rms_pct, min_rms) << static_cast<int>(a);
    EXPECT_EQ(r.test_rms_pct_per_output.size(), 2);
  }
}

TEST(TrainerTest, ReportsEveryNCyclesAndAfterTheLast) {
  SmoothSource source;
  TrainingOptions o = SmallOptions();
  o.max_cycles = 20;
  o.report_every = 7;
  std::vector<int64_t> seen;
  const TrainingResult r =
      MustTrain(source, o, nullptr,
                [&](const CycleReport& c) { seen.push_back(c.cycle); });
  EXPECT_EQ(seen, (std::vector<int64_t>{7, 14, 20}));
  ASSERT_EQ(r.curve.size(), 3u);
  EXPECT_EQ(r.curve[2].cycle, 20);
  EXPECT_FALSE(std::isnan(r.curve[0].test_rms_pct));
}

TEST(TrainerTest, SkipsTestEvaluationWhenAsked) {
  SmoothSource source;
  TrainingOptions o = SmallOptions();
  o.max_cycles = 3;
  o.evaluate_test_at_reports = false;
  const TrainingResult r = MustTrain(source, o);
  ASSERT_EQ(r.curve.size(), 3u);
  EXPECT_TRUE(std::isnan(r.curve[0].test_rms_pct));
  EXPECT_FALSE(std::isnan(r.test_rms_pct));
}

// Same seed, same weights, whatever the pool size.
TEST(TrainerTest, BitIdenticalAcrossThreadCounts) {
  SmoothSource source;
  std::vector<TrainingOptions> configs;
  TrainingOptions batch = SmallOptions();
  batch.max_cycles = 30;
  batch.chunk_size = 16;
  configs.push_back(batch);
  TrainingOptions adam = batch;
  adam.algorithm = Algorithm::kAdam;
  adam.adam_minibatches = 3;
  adam.adam_decay = 0.5;
  adam.adam_decay_cycles = 10;
  configs.push_back(adam);
  TrainingOptions lm = batch;
  lm.algorithm = Algorithm::kLevenbergMarquardt;
  lm.max_cycles = 5;
  configs.push_back(lm);
  TrainingOptions noisy = batch;
  noisy.momentum = 0.8;
  noisy.weight_noise = true;
  noisy.stall_cycles = 3;
  noisy.stall_relative_improvement = 0.5;
  noisy.adaptive_rates = true;
  noisy.reverse_bad_steps = true;
  configs.push_back(noisy);
  TrainingOptions doubles = batch;
  doubles.precision = Precision::kDouble;
  doubles.algorithm = Algorithm::kRprop;
  configs.push_back(doubles);
  ThreadPool one(1), two(2), eight(8);
  for (size_t i = 0; i < configs.size(); ++i) {
    const TrainingResult r0 = MustTrain(source, configs[i], nullptr);
    const TrainingResult r1 = MustTrain(source, configs[i], &one);
    const TrainingResult r2 = MustTrain(source, configs[i], &two);
    const TrainingResult r8 = MustTrain(source, configs[i], &eight);
    TrainingOptions share = configs[i];
    share.max_threads = 3;
    const TrainingResult r8_share = MustTrain(source, share, &eight);
    EXPECT_EQ(r0.network.weights, r8_share.network.weights) << i;
    EXPECT_EQ(r0.network.weights, r1.network.weights) << i;
    EXPECT_EQ(r0.network.weights, r2.network.weights) << i;
    EXPECT_EQ(r0.network.weights, r8.network.weights) << i;
    EXPECT_EQ(r0.train_rms_pct, r8.train_rms_pct) << i;
  }
}

TEST(TrainerTest, DifferentSeedsDiffer) {
  SmoothSource source;
  TrainingOptions o = SmallOptions();
  o.max_cycles = 5;
  const TrainingResult a = MustTrain(source, o);
  o.seed = 6;
  const TrainingResult b = MustTrain(source, o);
  EXPECT_NE(a.network.weights, b.network.weights);
}

TEST(TrainerTest, AccuracyGoalStopsEarly) {
  SmoothSource source;
  TrainingOptions o = SmallOptions();
  o.max_cycles = 100000;
  o.target_rms_pct = 5.0;
  const TrainingResult r = MustTrain(source, o);
  EXPECT_EQ(r.stop_reason, StopReason::kTargetReached);
  EXPECT_LT(r.cycles, o.max_cycles);
  ASSERT_GE(r.curve.size(), 2u);
  EXPECT_LE(r.curve.back().train_rms_pct, 5.0);
  EXPECT_GT(r.curve[r.curve.size() - 2].train_rms_pct, 5.0);
}

TEST(TrainerTest, ReversalKeepsAcceptedErrorFromRising) {
  SmoothSource source;
  TrainingOptions o = SmallOptions();
  o.learning_rate_hidden = o.learning_rate_output = 8.0;  // overshoots
  o.max_cycles = 150;
  // Without reversal the over-large rate makes E rise somewhere.
  const TrainingResult plain = MustTrain(source, o);
  bool rose = false;
  for (size_t i = 1; i < plain.curve.size(); ++i) {
    rose |= plain.curve[i].train_rms_pct > plain.curve[i - 1].train_rms_pct;
  }
  EXPECT_TRUE(rose);
  o.reverse_bad_steps = true;
  const TrainingResult r = MustTrain(source, o);
  int reversed = 0;
  for (size_t i = 1; i < r.curve.size(); ++i) {
    EXPECT_LE(r.curve[i].train_rms_pct, r.curve[i - 1].train_rms_pct) << i;
    if (r.curve[i].step_reversed) {
      ++reversed;
      // Reversal restores the weights and cuts the rates.
      EXPECT_EQ(r.curve[i].train_rms_pct, r.curve[i - 1].train_rms_pct);
      EXPECT_DOUBLE_EQ(r.curve[i].learning_rate_hidden,
                       r.curve[i - 1].learning_rate_hidden * o.rate_decrease);
    }
  }
  EXPECT_GT(reversed, 0);
}

TEST(TrainerTest, AdaptiveRatesFollowTheError) {
  SmoothSource source;
  TrainingOptions o = SmallOptions();
  o.learning_rate_hidden = 2.0;
  o.learning_rate_output = 1.0;
  o.adaptive_rates = true;
  o.rate_increase = 1.1;
  o.rate_decrease = 0.6;
  o.max_cycles = 150;
  const TrainingResult r = MustTrain(source, o);
  int ups = 0, downs = 0;
  for (size_t i = 1; i < r.curve.size(); ++i) {
    const CycleReport& a = r.curve[i - 1];
    const CycleReport& b = r.curve[i];
    if (b.train_rms_pct < a.train_rms_pct) {
      ++ups;
      EXPECT_DOUBLE_EQ(b.learning_rate_hidden, a.learning_rate_hidden * 1.1);
      EXPECT_DOUBLE_EQ(b.learning_rate_output, a.learning_rate_output * 1.1);
    } else if (b.train_rms_pct > a.train_rms_pct) {
      ++downs;
      EXPECT_DOUBLE_EQ(b.learning_rate_hidden, a.learning_rate_hidden * 0.6);
      EXPECT_DOUBLE_EQ(b.learning_rate_output, a.learning_rate_output * 0.6);
    }
  }
  EXPECT_GT(ups, 0);
  EXPECT_GT(downs, 0);
  // Separate layer rates keep their ratio.
  EXPECT_DOUBLE_EQ(r.curve.back().learning_rate_hidden,
                   2.0 * r.curve.back().learning_rate_output);
}

TEST(TrainerTest, FixedRatesStayFixed) {
  SmoothSource source;
  TrainingOptions o = SmallOptions();
  o.learning_rate_hidden = 0.3;
  o.learning_rate_output = 0.2;
  o.max_cycles = 10;
  for (const CycleReport& c : MustTrain(source, o).curve) {
    EXPECT_EQ(c.learning_rate_hidden, 0.3);
    EXPECT_EQ(c.learning_rate_output, 0.2);
  }
}

TEST(TrainerTest, MomentumAcceleratesOnSmoothValley) {
  TeacherSource source;
  TrainingOptions o = SmallOptions();
  o.hidden_units = 3;
  o.learning_rate_hidden = o.learning_rate_output = 0.05;  // slow descent
  o.max_cycles = 300;
  const TrainingResult plain = MustTrain(source, o);
  o.momentum = 0.9;
  const TrainingResult fast = MustTrain(source, o);
  EXPECT_NE(plain.curve[5].train_rms_pct, fast.curve[5].train_rms_pct);
  EXPECT_LT(fast.train_rms_pct, 0.7 * plain.train_rms_pct);
}

TEST(TrainerTest, NoiseOnlyOnStallAndBestWeightsReturned) {
  SmoothSource source;
  TrainingOptions o = SmallOptions();
  o.precision = Precision::kDouble;
  o.weight_noise = true;
  o.stall_cycles = 20;
  o.stall_relative_improvement = 0.05;
  o.noise_scale = 0.2;
  o.max_cycles = 400;
  const TrainingResult r = MustTrain(source, o);
  ASSERT_EQ(r.curve.size(), 400u);
  int noises = 0;
  bool noise_raised_error = false;
  double min_rms = r.curve[0].train_rms_pct;
  for (size_t i = 0; i < r.curve.size(); ++i) {
    min_rms = std::min(min_rms, r.curve[i].train_rms_pct);
    if (!r.curve[i].noise_applied) continue;
    ++noises;
    ASSERT_GE(i, static_cast<size_t>(o.stall_cycles));
    // The stall_cycles cycles before the noise improved E (proportional to
    // rms^2) by under 2 x stall_relative_improvement.
    const double before = std::pow(r.curve[i - 1].train_rms_pct, 2);
    const double window_start =
        std::pow(r.curve[i - 1 - o.stall_cycles + 1].train_rms_pct, 2);
    EXPECT_GT(before, window_start * (1 - 2 * o.stall_relative_improvement));
    noise_raised_error |= r.curve[i].train_rms_pct > before;
  }
  EXPECT_GT(noises, 0);
  EXPECT_TRUE(noise_raised_error);
  EXPECT_DOUBLE_EQ(r.train_rms_pct, min_rms);
  // The returned weights really have that error on the training set.
  Rng rng(o.seed);
  PatternSet train;
  source.Draw(o.training_patterns, rng, &train);
  MatrixXd outputs;
  EvaluateNetwork(r.network, train.inputs, &outputs);
  EXPECT_NEAR(RmsPct(train.targets, outputs), min_rms, 1e-9 * min_rms);

  o.weight_noise = false;
  for (const CycleReport& c : MustTrain(source, o).curve) {
    EXPECT_FALSE(c.noise_applied);
  }
}

TEST(TrainerTest, StopFlagFromCallbackEndsWithinOneCycle) {
  SmoothSource source;
  TrainingOptions o = SmallOptions();
  o.max_cycles = 1000000;
  std::atomic<bool> stop{false};
  const TrainingResult r = MustTrain(
      source, o, nullptr,
      [&](const CycleReport& c) {
        if (c.cycle == 5) stop = true;
      },
      &stop);
  EXPECT_EQ(r.stop_reason, StopReason::kStopRequested);
  EXPECT_EQ(r.cycles, 5);
}

TEST(TrainerTest, MaxSecondsStopsTheRun) {
  SmoothSource source;
  TrainingOptions o = SmallOptions();
  o.max_cycles = 1000000000;
  o.max_seconds = 0.2;
  o.report_every = 1000;
  const TrainingResult r = MustTrain(source, o);
  EXPECT_EQ(r.stop_reason, StopReason::kTimeLimit);
  EXPECT_GE(r.elapsed_seconds, 0.2);
  EXPECT_LT(r.cycles, o.max_cycles);
}

TEST(TrainerTest, LevenbergMarquardtBeatsBatchOnReachableFloor) {
  TeacherSource source;
  TrainingOptions o = SmallOptions();
  o.hidden_units = 4;  // one spare unit: the floor is reachable
  o.seed = 1;
  o.max_cycles = 100;
  o.learning_rate_hidden = o.learning_rate_output = 1.0;
  const TrainingResult batch = MustTrain(source, o);
  o.algorithm = Algorithm::kLevenbergMarquardt;
  const TrainingResult lm = MustTrain(source, o);
  EXPECT_LT(lm.train_rms_pct, 0.01 * batch.train_rms_pct);
  EXPECT_LT(lm.train_rms_pct, 1e-6);
  // LM never accepts a step that raises E. At the floor the residuals are
  // rounding noise, and the gradient pass that re-evaluates E after a step
  // rounds differently from the forward pass that accepted it, hence the
  // absolute slack.
  for (size_t i = 1; i < lm.curve.size(); ++i) {
    EXPECT_LE(lm.curve[i].train_rms_pct, lm.curve[i - 1].train_rms_pct + 1e-12);
  }
}

TEST(TrainerTest, ZeroTestPatternsGivesNaNTestError) {
  SmoothSource source;
  TrainingOptions o = SmallOptions();
  o.test_patterns = 0;
  o.max_cycles = 3;
  const TrainingResult r = MustTrain(source, o);
  EXPECT_TRUE(std::isnan(r.test_rms_pct));
  EXPECT_FALSE(std::isnan(r.train_rms_pct));
}

// Two tanh hidden layers learn the smooth function well below the best
// constant predictor, with each algorithm that supports them.
// With a readout every rms_pct is the readout's: recomputed here from the
// result's network on the same draws, for one- and two-layer networks,
// full-batch and minibatch algorithms.
TEST(TrainerReadoutTest, EveryRmsPctMeasuresTheReadout) {
  const SummedSmoothSource source;
  ThreadPool pool(2);
  for (int layers : {1, 2}) {
    for (int minibatches : {1, 4}) {
      SCOPED_TRACE(::testing::Message()
                   << layers << " layers, " << minibatches << " minibatches");
      TrainingOptions o = SmallOptions();
      o.algorithm = Algorithm::kAdam;
      o.adam_learning_rate = 0.02;
      o.adam_minibatches = minibatches;
      o.hidden_layers = layers;
      o.precision = Precision::kDouble;
      o.max_cycles = 100;
      const TrainingResult r = MustTrain(source, o, &pool);
      Rng rng(o.seed);
      PatternSet train, test;
      source.Draw(o.training_patterns, rng, &train);
      source.Draw(o.test_patterns, rng, &test);
      MatrixXd train_out, test_out;
      EvaluateNetwork(r.network, train.inputs, &train_out);
      EvaluateNetwork(r.network, test.inputs, &test_out);
      const double train_rms =
          RmsPct(train.measured, train_out.colwise().sum());
      const double test_rms = RmsPct(test.measured, test_out.colwise().sum());
      EXPECT_NEAR(r.train_rms_pct, train_rms, 1e-9 * train_rms);
      EXPECT_NEAR(r.test_rms_pct, test_rms, 1e-9 * test_rms);
      ASSERT_EQ(r.test_rms_pct_per_output.size(), 1);
      EXPECT_NEAR(r.test_rms_pct_per_output[0], test_rms, 1e-9 * test_rms);
      // Not the loss on the two targets, which is another number.
      EXPECT_GT(std::abs(RmsPct(train.targets, train_out) - train_rms), 1e-3);
      // The best weights are the lowest measured error of every report.
      double lowest = r.curve.front().train_rms_pct;
      for (const CycleReport& c : r.curve) {
        lowest = std::min(lowest, c.train_rms_pct);
      }
      EXPECT_LE(r.train_rms_pct, lowest * (1 + 1e-12));
      EXPECT_LT(r.test_rms_pct,
                0.8 * ConstantPredictorRmsPct(train.measured, test.measured));
    }
  }
}

TEST(TrainerReadoutTest, TargetStopsOnTheMeasuredError) {
  const SummedSmoothSource source;
  TrainingOptions o = SmallOptions();
  o.algorithm = Algorithm::kAdam;
  o.adam_learning_rate = 0.02;
  o.precision = Precision::kDouble;
  o.max_cycles = 5000;
  o.target_rms_pct = 8.0;
  const TrainingResult r = MustTrain(source, o);
  EXPECT_EQ(r.stop_reason, StopReason::kTargetReached);
  EXPECT_LE(r.curve.back().train_rms_pct, 8.0);
  EXPECT_GT(r.curve.front().train_rms_pct, 8.0);
}

TEST(DeepTrainerTest, TwoHiddenLayersLearn) {
  SmoothSource source;
  const double baseline = BaselineRms(source, SmallOptions());
  for (Algorithm a : {Algorithm::kBatch, Algorithm::kRprop, Algorithm::kAdam}) {
    for (Precision precision : {Precision::kFloat, Precision::kDouble}) {
      TrainingOptions o = SmallOptions();
      o.algorithm = a;
      o.precision = precision;
      o.hidden_layers = 2;
      if (a == Algorithm::kAdam) {
        o.adam_learning_rate = 0.01;
        o.adam_minibatches = 4;
      }
      const TrainingResult r = MustTrain(source, o);
      EXPECT_LT(r.test_rms_pct, 0.3 * baseline) << static_cast<int>(a);
      EXPECT_EQ(r.network.hidden_layers, 2);
      EXPECT_EQ(r.network.weights.size(),
                NumNetworkParameters(2, 8, 2, /*hidden_layers=*/2));
      // The result's weights really have the reported training error.
      Rng rng(o.seed);
      PatternSet train;
      source.Draw(o.training_patterns, rng, &train);
      MatrixXd outputs;
      EvaluateNetwork(r.network, train.inputs, &outputs);
      const double tolerance = precision == Precision::kFloat ? 1e-4 : 1e-9;
      EXPECT_NEAR(RmsPct(train.targets, outputs), r.train_rms_pct,
                  tolerance * r.train_rms_pct);
    }
  }
}

TEST(DeepTrainerTest, BitIdenticalAcrossThreadCounts) {
  SmoothSource source;
  TrainingOptions batch = SmallOptions();
  batch.hidden_layers = 3;
  batch.max_cycles = 20;
  batch.chunk_size = 16;
  batch.momentum = 0.5;
  batch.weight_noise = true;
  batch.stall_cycles = 3;
  batch.stall_relative_improvement = 0.5;
  batch.adaptive_rates = true;
  batch.reverse_bad_steps = true;
  TrainingOptions adam = batch;
  adam.algorithm = Algorithm::kAdam;
  adam.adam_minibatches = 3;
  adam.adam_decay = 0.5;
  adam.adam_decay_cycles = 10;
  TrainingOptions rprop = batch;
  rprop.algorithm = Algorithm::kRprop;
  rprop.precision = Precision::kDouble;
  ThreadPool one(1), two(2), eight(8);
  for (const TrainingOptions& o : {batch, adam, rprop}) {
    const TrainingResult r0 = MustTrain(source, o, nullptr);
    const TrainingResult r1 = MustTrain(source, o, &one);
    const TrainingResult r2 = MustTrain(source, o, &two);
    const TrainingResult r8 = MustTrain(source, o, &eight);
    EXPECT_EQ(r0.network.weights, r1.network.weights);
    EXPECT_EQ(r0.network.weights, r2.network.weights);
    EXPECT_EQ(r0.network.weights, r8.network.weights);
    EXPECT_EQ(r0.train_rms_pct, r8.train_rms_pct);
    EXPECT_EQ(r0.test_rms_pct, r8.test_rms_pct);
  }
}

TEST(DeepTrainerTest, HiddenLayersValidated) {
  TrainingOptions o;
  o.hidden_layers = 5;
  EXPECT_EQ(ValidateTrainingOptions(o).message(),
            "training.hidden_layers: must be in [1, 4], got 5");
  o.hidden_layers = 0;
  EXPECT_EQ(ValidateTrainingOptions(o).code(),
            absl::StatusCode::kInvalidArgument);
  for (Algorithm a : {Algorithm::kOnlineFresh, Algorithm::kOnlineCycled,
                      Algorithm::kLevenbergMarquardt}) {
    o = TrainingOptions();
    o.algorithm = a;
    o.hidden_layers = 2;
    const absl::Status s = ValidateTrainingOptions(o);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_EQ(s.message().rfind("training.hidden_layers: ", 0), 0u) << s;
    o.hidden_layers = 1;
    EXPECT_TRUE(ValidateTrainingOptions(o).ok());
  }
  o = TrainingOptions();
  o.checkpoint_every = -1;
  EXPECT_EQ(ValidateTrainingOptions(o).message(),
            "training.checkpoint_every: must be in [0, 9223372036854775807], "
            "got -1");
}

// A source that returns three columns per pattern asked for (as a
// per-sensor source does): every mean and rms_pct is over what it returned.
class TripleSource : public PatternSource {
 public:
  int num_inputs() const override { return 2; }
  int num_outputs() const override { return 2; }
  void Draw(int count, Rng& rng, PatternSet* out) const override {
    smooth_.Draw(3 * count, rng, out);
  }

 private:
  SmoothSource smooth_;
};

TEST(DeepTrainerTest, UsesTheSetSizeTheSourceReturned) {
  TripleSource source;
  for (int layers : {1, 2}) {
    for (Algorithm a :
         {Algorithm::kBatch, Algorithm::kAdam, Algorithm::kOnlineFresh}) {
      if (layers > 1 && a == Algorithm::kOnlineFresh) continue;
      TrainingOptions o = SmallOptions();
      o.training_patterns = 50;  // 150 columns
      o.test_patterns = 20;      // 60 columns
      o.hidden_layers = layers;
      o.precision = Precision::kDouble;
      o.max_cycles = 20;
      o.algorithm = a;
      o.adam_minibatches = a == Algorithm::kAdam ? 50 : 1;
      if (a == Algorithm::kOnlineFresh) {
        o.learning_rate_hidden = o.learning_rate_output = 0.05;
      }
      const TrainingResult r = MustTrain(source, o);
      Rng rng(o.seed);
      PatternSet train, test;
      source.Draw(o.training_patterns, rng, &train);
      source.Draw(o.test_patterns, rng, &test);
      ASSERT_EQ(train.size(), 150);
      MatrixXd outputs;
      EvaluateNetwork(r.network, train.inputs, &outputs);
      EXPECT_NEAR(RmsPct(train.targets, outputs), r.train_rms_pct,
                  1e-9 * r.train_rms_pct)
          << layers << " " << static_cast<int>(a);
      EvaluateNetwork(r.network, test.inputs, &outputs);
      EXPECT_NEAR(RmsPct(test.targets, outputs), r.test_rms_pct,
                  1e-9 * r.test_rms_pct);
    }
  }
}

}  // namespace
}  // namespace roboemu

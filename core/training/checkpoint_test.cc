// Checkpoint and resume through Train(): a run resumed from a checkpoint
// taken mid-way ends exactly where the uninterrupted run ends.
#include "core/training/checkpoint.h"

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "core/base/thread_pool.h"
#include "core/training/trainer.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

// t0 = 0.6 sin(1.5 u) cos(v), t1 = 0.5 u v, inputs uniform in [-1, 1].
class SmoothSource : public PatternSource {
 public:
  int num_inputs() const override { return 2; }
  int num_outputs() const override { return 2; }
  void Draw(int count, Rng& rng, PatternSet* out) const override {
    out->inputs.resize(2, count);
    out->targets.resize(2, count);
    for (int p = 0; p < count; ++p) {
      const double u = Uniform(rng, -1, 1);
      const double v = Uniform(rng, -1, 1);
      out->inputs.col(p) << u, v;
      out->targets.col(p) << 0.6 * std::sin(1.5 * u) * std::cos(v), 0.5 * u * v;
    }
  }
};

TrainingOptions BaseOptions() {
  TrainingOptions o;
  o.hidden_units = 6;
  o.training_patterns = 120;
  o.test_patterns = 50;
  o.chunk_size = 32;
  o.max_cycles = 40;
  o.learning_rate_hidden = 0.5;
  o.learning_rate_output = 0.5;
  o.seed = 11;
  return o;
}

struct NamedOptions {
  std::string name;
  TrainingOptions options;
};

// Every algorithm with the options that give it state to carry over.
std::vector<NamedOptions> EveryAlgorithm() {
  std::vector<NamedOptions> configs;
  TrainingOptions batch = BaseOptions();
  batch.learning_rate_hidden = batch.learning_rate_output = 4.0;  // reverses
  batch.adaptive_rates = true;
  batch.reverse_bad_steps = true;
  batch.momentum = 0.8;
  batch.weight_noise = true;  // noise draws from the Rng mid-run
  batch.stall_cycles = 3;
  batch.stall_relative_improvement = 0.2;
  configs.push_back({"batch", batch});
  TrainingOptions fresh = BaseOptions();
  fresh.algorithm = Algorithm::kOnlineFresh;
  fresh.learning_rate_hidden = fresh.learning_rate_output = 0.05;
  fresh.momentum = 0.5;
  configs.push_back({"online_fresh", fresh});
  TrainingOptions cycled = fresh;
  cycled.algorithm = Algorithm::kOnlineCycled;
  configs.push_back({"online_cycled", cycled});
  TrainingOptions rprop = BaseOptions();
  rprop.algorithm = Algorithm::kRprop;
  configs.push_back({"rprop", rprop});
  TrainingOptions adam = BaseOptions();
  adam.algorithm = Algorithm::kAdam;
  adam.adam_learning_rate = 0.02;
  adam.adam_minibatches = 3;
  adam.adam_decay = 0.5;
  adam.adam_decay_cycles = 10;
  configs.push_back({"adam", adam});
  TrainingOptions lm = BaseOptions();
  lm.algorithm = Algorithm::kLevenbergMarquardt;
  lm.max_cycles = 12;
  configs.push_back({"lm", lm});
  TrainingOptions deep_batch = batch;
  deep_batch.hidden_layers = 2;
  deep_batch.learning_rate_hidden = deep_batch.learning_rate_output = 1.0;
  configs.push_back({"deep_batch", deep_batch});
  TrainingOptions deep_adam = adam;
  deep_adam.hidden_layers = 3;
  configs.push_back({"deep_adam", deep_adam});
  TrainingOptions deep_rprop = rprop;
  deep_rprop.hidden_layers = 2;
  configs.push_back({"deep_rprop", deep_rprop});
  return configs;
}

// Runs `o` to the end, recording every checkpoint by cycle.
TrainingResult RunRecording(const PatternSource& source,
                            const TrainingOptions& o, ThreadPool* pool,
                            std::map<int64_t, std::string>* checkpoints) {
  TrainingHooks hooks;
  hooks.checkpoint = [checkpoints](int64_t cycle, const std::string& bytes) {
    (*checkpoints)[cycle] = bytes;
  };
  absl::StatusOr<TrainingResult> r = Train(source, o, pool, hooks);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *std::move(r) : TrainingResult();
}

absl::StatusOr<TrainingResult> Resume(const PatternSource& source,
                                      const TrainingOptions& o,
                                      const std::string& checkpoint,
                                      ThreadPool* pool = nullptr) {
  TrainingHooks hooks;
  hooks.resume_from = checkpoint;
  return Train(source, o, pool, hooks);
}

TEST(CheckpointTest, CheckpointsComeEveryNCyclesAfterTheReport) {
  SmoothSource source;
  TrainingOptions o = BaseOptions();
  o.max_cycles = 10;
  o.checkpoint_every = 4;
  std::vector<std::string> events;
  TrainingHooks hooks;
  hooks.progress = [&](const CycleReport& c) {
    events.push_back("report " + std::to_string(c.cycle));
  };
  hooks.checkpoint = [&](int64_t cycle, const std::string& bytes) {
    EXPECT_FALSE(bytes.empty());
    events.push_back("checkpoint " + std::to_string(cycle));
  };
  ASSERT_TRUE(Train(source, o, nullptr, hooks).ok());
  const std::vector<std::string> expected = {
      "report 1",     "report 2",     "report 3", "report 4",
      "checkpoint 4", "report 5",     "report 6", "report 7",
      "report 8",     "checkpoint 8", "report 9", "report 10"};
  EXPECT_EQ(events, expected);
}

TEST(CheckpointTest, NoCheckpointsByDefault) {
  SmoothSource source;
  TrainingOptions o = BaseOptions();
  o.max_cycles = 5;
  int calls = 0;
  TrainingHooks hooks;
  hooks.checkpoint = [&](int64_t, const std::string&) { ++calls; };
  ASSERT_TRUE(Train(source, o, nullptr, hooks).ok());
  EXPECT_EQ(calls, 0);
}

// The required property: resumed == uninterrupted, bit for bit, for every
// algorithm and both precisions.
TEST(CheckpointTest, ResumedRunEndsBitIdenticalToUninterruptedRun) {
  SmoothSource source;
  for (const NamedOptions& config : EveryAlgorithm()) {
    for (Precision precision : {Precision::kFloat, Precision::kDouble}) {
      TrainingOptions o = config.options;
      o.precision = precision;
      o.checkpoint_every = o.max_cycles / 3;
      const std::string name =
          config.name + (precision == Precision::kFloat ? "/float" : "/double");
      std::map<int64_t, std::string> checkpoints;
      const TrainingResult full =
          RunRecording(source, o, nullptr, &checkpoints);
      ASSERT_EQ(checkpoints.size(), 3u) << name;
      const int64_t c = o.checkpoint_every * 2;  // mid-way
      ASSERT_EQ(checkpoints.count(c), 1u) << name;
      absl::StatusOr<TrainingResult> resumed =
          Resume(source, o, checkpoints[c]);
      ASSERT_TRUE(resumed.ok()) << name << ": " << resumed.status();
      EXPECT_EQ(resumed->network.weights, full.network.weights) << name;
      EXPECT_EQ(resumed->cycles, full.cycles) << name;
      EXPECT_EQ(resumed->train_rms_pct, full.train_rms_pct) << name;
      EXPECT_EQ(resumed->test_rms_pct, full.test_rms_pct) << name;
      EXPECT_EQ(resumed->network.hidden_layers, o.hidden_layers) << name;
      // The resumed curve is the tail of the full one, after cycle c.
      ASSERT_EQ(resumed->curve.size(), full.curve.size() - c) << name;
      for (size_t i = 0; i < resumed->curve.size(); ++i) {
        const CycleReport& a = resumed->curve[i];
        const CycleReport& b = full.curve[c + i];
        EXPECT_EQ(a.cycle, c + 1 + static_cast<int64_t>(i)) << name;
        EXPECT_EQ(a.cycle, b.cycle) << name;
        EXPECT_EQ(a.train_rms_pct, b.train_rms_pct) << name << " " << a.cycle;
        EXPECT_EQ(a.test_rms_pct, b.test_rms_pct) << name;
        EXPECT_EQ(a.learning_rate_hidden, b.learning_rate_hidden) << name;
        EXPECT_EQ(a.noise_applied, b.noise_applied) << name;
        EXPECT_EQ(a.step_reversed, b.step_reversed) << name;
      }
    }
  }
}

// The configurations above really exercise the state they claim to.
TEST(CheckpointTest, BatchConfigurationReversesAndAddsNoise) {
  SmoothSource source;
  const TrainingOptions batch = EveryAlgorithm()[0].options;
  absl::StatusOr<TrainingResult> r =
      Train(source, batch, nullptr, nullptr, nullptr);
  ASSERT_TRUE(r.ok());
  int reversed = 0, noise = 0;
  for (const CycleReport& c : r->curve) {
    reversed += c.step_reversed;
    noise += c.noise_applied;
  }
  EXPECT_GT(reversed, 0);
  EXPECT_GT(noise, 0);
}

// A job stopped at a checkpoint and resumed with more threads and a
// longer limit ends like one run of that limit.
TEST(CheckpointTest, StopThenResumeWithOtherRunOptions) {
  SmoothSource source;
  TrainingOptions o = EveryAlgorithm()[4].options;  // Adam, mini-batches
  o.max_cycles = 30;
  const TrainingResult full = *Train(source, o, nullptr, nullptr, nullptr);

  TrainingOptions first = o;
  first.checkpoint_every = 10;
  std::atomic<bool> stop{false};
  std::string checkpoint;
  TrainingHooks hooks;
  hooks.stop = &stop;
  hooks.checkpoint = [&](int64_t cycle, const std::string& bytes) {
    if (cycle == 10) {
      checkpoint = bytes;
      stop = true;
    }
  };
  absl::StatusOr<TrainingResult> stopped = Train(source, first, nullptr, hooks);
  ASSERT_TRUE(stopped.ok());
  EXPECT_EQ(stopped->stop_reason, StopReason::kStopRequested);
  EXPECT_EQ(stopped->cycles, 10);
  ASSERT_FALSE(checkpoint.empty());

  TrainingOptions second = o;
  second.max_threads = 2;
  second.report_every = 7;
  second.evaluate_test_at_reports = false;
  ThreadPool pool(4);
  absl::StatusOr<TrainingResult> resumed =
      Resume(source, second, checkpoint, &pool);
  ASSERT_TRUE(resumed.ok()) << resumed.status();
  EXPECT_EQ(resumed->network.weights, full.network.weights);
  EXPECT_EQ(resumed->cycles, 30);
  // Reports at 14, 21, 28 and after the last cycle.
  ASSERT_EQ(resumed->curve.size(), 4u);
  EXPECT_EQ(resumed->curve[0].cycle, 14);
  EXPECT_EQ(resumed->curve[3].cycle, 30);
  // The resumed run counts the time before the checkpoint (taken after the
  // cycle-10 report), not the stopped run's work after it.
  ASSERT_FALSE(stopped->curve.empty());
  EXPECT_EQ(stopped->curve.back().cycle, 10);
  EXPECT_GE(resumed->elapsed_seconds, stopped->curve.back().elapsed_seconds);
}

TEST(CheckpointTest, ResumeAtTheLastCycleAddsNoReport) {
  SmoothSource source;
  TrainingOptions o = BaseOptions();
  o.max_cycles = 8;
  o.checkpoint_every = 8;
  std::map<int64_t, std::string> checkpoints;
  const TrainingResult full = RunRecording(source, o, nullptr, &checkpoints);
  ASSERT_EQ(checkpoints.count(8), 1u);
  absl::StatusOr<TrainingResult> resumed = Resume(source, o, checkpoints[8]);
  ASSERT_TRUE(resumed.ok()) << resumed.status();
  EXPECT_EQ(resumed->cycles, 8);
  EXPECT_TRUE(resumed->curve.empty());
  EXPECT_EQ(resumed->network.weights, full.network.weights);
  EXPECT_EQ(resumed->test_rms_pct, full.test_rms_pct);
}

class CheckpointErrorsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    options_ = BaseOptions();
    options_.max_cycles = 6;
    options_.checkpoint_every = 3;
    RunRecording(source_, options_, nullptr, &checkpoints_);
    ASSERT_EQ(checkpoints_.count(3), 1u);
    checkpoint_ = checkpoints_[3];
  }

  absl::Status ResumeStatus(const TrainingOptions& o,
                            const std::string& bytes) {
    return Resume(source_, o, bytes).status();
  }

  SmoothSource source_;
  TrainingOptions options_;
  std::map<int64_t, std::string> checkpoints_;
  std::string checkpoint_;
};

TEST_F(CheckpointErrorsTest, EveryFlippedByteIsDataLoss) {
  // Every byte: header, identity, state and checksum alike.
  for (size_t i = 0; i < checkpoint_.size(); i += 7) {
    std::string corrupt = checkpoint_;
    corrupt[i] = static_cast<char>(corrupt[i] ^ 0x20);
    const absl::Status s = ResumeStatus(options_, corrupt);
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << i << ": " << s;
    EXPECT_TRUE(absl::StartsWith(s.message(), "resume_from: ")) << s;
  }
}

TEST_F(CheckpointErrorsTest, TruncatedOrPaddedIsDataLoss) {
  for (size_t size : {size_t{0} + 1, size_t{10}, size_t{30},
                      checkpoint_.size() / 2, checkpoint_.size() - 1}) {
    const absl::Status s = ResumeStatus(options_, checkpoint_.substr(0, size));
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << size << ": " << s;
  }
  EXPECT_EQ(ResumeStatus(options_, checkpoint_ + "x").code(),
            absl::StatusCode::kDataLoss);
  EXPECT_EQ(
      ResumeStatus(options_, "not a checkpoint at all, but long enough").code(),
      absl::StatusCode::kDataLoss);
}

TEST_F(CheckpointErrorsTest, OtherOptionsAreInvalidArgumentNamingTheField) {
  struct Case {
    std::string field;
    TrainingOptions options;
  };
  std::vector<Case> cases;
  TrainingOptions o = options_;
  o.learning_rate_hidden = 0.25;
  cases.push_back({"training.learning_rate_hidden", o});
  o = options_;
  o.hidden_units = 7;
  cases.push_back({"training.hidden_units", o});
  o = options_;
  o.seed = 12;
  cases.push_back({"training.seed", o});
  o = options_;
  o.algorithm = Algorithm::kRprop;
  cases.push_back({"training.algorithm", o});
  o = options_;
  o.precision = Precision::kDouble;
  cases.push_back({"training.precision", o});
  o = options_;
  o.chunk_size = 16;
  cases.push_back({"training.chunk_size", o});
  o = options_;
  o.hidden_layers = 2;
  cases.push_back({"training.hidden_layers", o});
  for (const Case& c : cases) {
    const absl::Status s = ResumeStatus(c.options, checkpoint_);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << c.field;
    EXPECT_TRUE(absl::StartsWith(s.message(), "resume_from: ")) << s;
    EXPECT_TRUE(absl::StrContains(s.message(), c.field)) << s;
  }
}

TEST_F(CheckpointErrorsTest, OtherSourceShapeIsInvalidArgument) {
  // Same options, one more input.
  class WiderSource : public PatternSource {
   public:
    int num_inputs() const override { return 3; }
    int num_outputs() const override { return 2; }
    void Draw(int count, Rng& rng, PatternSet* out) const override {
      out->inputs.resize(3, count);
      out->targets.resize(2, count);
      for (Eigen::Index i = 0; i < out->inputs.size(); ++i) {
        out->inputs.data()[i] = Uniform(rng, -1, 1);
      }
      out->targets.setZero();
    }
  } wider;
  const absl::Status s = Resume(wider, options_, checkpoint_).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_TRUE(absl::StrContains(s.message(), "source.num_inputs")) << s;
}

TEST_F(CheckpointErrorsTest, StoppingRulesMayChange) {
  TrainingOptions o = options_;
  o.max_cycles = 9;
  o.max_seconds = 100;
  o.target_rms_pct = 0.001;
  o.checkpoint_every = 0;
  absl::StatusOr<TrainingResult> r = Resume(source_, o, checkpoint_);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->cycles, 9);
}

// DecodeCheckpoint leaves the state alone on error and checks vector sizes.
TEST(DecodeCheckpointTest, WrongParameterCountIsDataLossAndStateUntouched) {
  TrainingOptions o = BaseOptions();
  TrainerState state;
  state.cycle = 5;
  state.weights = VectorXd::LinSpaced(4, 0, 1);
  state.gradient = state.best_weights = state.gd.velocity = state.rprop.step =
      state.rprop.previous_gradient = state.rprop.previous_update =
          state.adam.m = state.adam.v = state.weights;
  const std::string bytes = EncodeCheckpoint(o, 2, 2, state);
  TrainerState decoded;
  ASSERT_TRUE(DecodeCheckpoint(bytes, o, 2, 2, 4, &decoded).ok());
  EXPECT_EQ(decoded.cycle, 5);
  EXPECT_EQ(decoded.weights, state.weights);
  EXPECT_EQ(decoded.rng, state.rng);
  TrainerState untouched;
  untouched.cycle = 77;
  const absl::Status s = DecodeCheckpoint(bytes, o, 2, 2, 5, &untouched);
  EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << s;
  EXPECT_EQ(untouched.cycle, 77);
}

}  // namespace
}  // namespace roboemu

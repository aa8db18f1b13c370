#include "core/emulator/emulator_training.h"

#include <cmath>
#include <memory>

#include "core/base/random.h"
#include "core/base/thread_pool.h"
#include "core/emulator/patterns.h"
#include "core/emulator/sensor_patterns.h"
#include "core/emulator/trained_emulator.h"
#include "core/training/metrics.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

using ::testing::HasSubstr;

TrainingOptions QuickAdam() {
  TrainingOptions o;
  o.algorithm = Algorithm::kAdam;
  o.hidden_units = 12;
  o.training_patterns = 60;
  o.test_patterns = 50;
  o.adam_learning_rate = 1e-2;
  o.max_cycles = 40;
  o.report_every = 1000;
  o.seed = 5;
  return o;
}

// The seed's encoding trains exactly as Train on EmulatorPatternSource.
TEST(TrainEmulatorTest, SeedEncodingIsPlainTrain) {
  ThreadPool pool(2);
  const EmulatorSpec spec = *StandardEmulatorSpec("en1");
  const TrainingOptions o = QuickAdam();
  auto source = EmulatorPatternSource::Create(spec);
  ASSERT_TRUE(source.ok());
  auto plain = Train(**source, o, &pool, TrainingHooks{});
  auto ours =
      TrainEmulator(spec, EmulatorEncoding(), o, &pool, TrainingHooks{});
  ASSERT_TRUE(plain.ok() && ours.ok()) << ours.status();
  EXPECT_EQ(ours->network.weights, plain->network.weights);
  EXPECT_EQ(ours->test_rms_pct_per_output, plain->test_rms_pct_per_output);
}

// A per-sensor run reports per-output errors at vehicle level, and they are
// those of the published emulator on the trainer's own test set.
// Checks a per-sensor result against the emulator queried at vehicle level
// on the job's test set, drawn here independently.
void ExpectVehicleLevelTestErrors(const EmulatorSpec& spec,
                                  const EmulatorEncoding& encoding,
                                  const TrainingOptions& o,
                                  const TrainingResult& r) {
  ASSERT_EQ(r.test_rms_pct_per_output.size(), 34);
  // Mean of the per-output squares = the overall mean square.
  const double overall =
      std::sqrt(r.test_rms_pct_per_output.squaredNorm() / 34.0);
  EXPECT_NEAR(overall, r.test_rms_pct, 1e-6 * r.test_rms_pct);

  auto vehicle = EmulatorPatternSource::Create(spec);
  ASSERT_TRUE(vehicle.ok());
  Rng rng(o.seed);
  PatternSet train, test;
  (*vehicle)->Draw(o.training_patterns, rng, &train);
  (*vehicle)->Draw(o.test_patterns, rng, &test);
  auto emulator = TrainedEmulator::Create(spec, encoding, r.network);
  ASSERT_TRUE(emulator.ok()) << emulator.status();
  MatrixXd physical_in =
      (*vehicle)->input_scaling().ToPhysical(test.inputs).transpose();
  MatrixXd out;
  ASSERT_TRUE((*emulator)->Query(physical_in, &out, nullptr).ok());
  const MatrixXd scaled_out =
      (*emulator)->output_scaling().ToScaled(out.transpose());
  const VectorXd expected = RmsPctPerOutput(test.targets, scaled_out);
  for (int s = 0; s < 34; ++s) {
    EXPECT_NEAR(r.test_rms_pct_per_output[s], expected[s], 1e-9) << s;
  }
  EXPECT_NEAR(r.test_rms_pct, RmsPct(test.targets, scaled_out),
              1e-9 * r.test_rms_pct);
  // And it learned something: below the constant predictor.
  EXPECT_LT(r.test_rms_pct,
            0.9 * ConstantPredictorRmsPct(train.targets, test.targets));
}

// The per-sensor forms report vehicle-level errors; the split form learns
// two parts, and every figure measures their combination, the reading.
TEST(TrainEmulatorTest, PerSensorFormsReportVehicleLevelErrors) {
  ThreadPool pool(2);
  const struct {
    const char* spec;
    EmulatorForm form;
    bool relative;
    int network_inputs, network_outputs;
  } cases[] = {{"en1", EmulatorForm::kPerSensor, false, 4, 1},
               {"en3", EmulatorForm::kPerSensorSplit, true, 8, 2}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.spec);
    const EmulatorSpec spec = *StandardEmulatorSpec(c.spec);
    TrainingOptions o = QuickAdam();
    o.precision = Precision::kDouble;
    EmulatorEncoding encoding;
    encoding.form = c.form;
    encoding.heading_cos_sin = true;
    encoding.relative_obstacles = c.relative;
    auto r = TrainEmulator(spec, encoding, o, &pool, TrainingHooks{});
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(r->network.num_inputs, c.network_inputs);
    EXPECT_EQ(r->network.num_outputs, c.network_outputs);
    ExpectVehicleLevelTestErrors(spec, encoding, o, *r);
  }
}

TEST(TrainEmulatorTest, EncodedWholeVehicleRuns) {
  ThreadPool pool(2);
  TrainingOptions o = QuickAdam();
  EmulatorEncoding encoding;
  encoding.straight_flag = true;
  auto r = TrainEmulator(*StandardEmulatorSpec("dyn1"), encoding, o, &pool,
                         TrainingHooks{});
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->network.num_inputs, 4);
  EXPECT_EQ(r->test_rms_pct_per_output.size(), 3);
}

TEST(TrainEmulatorTest, RejectsEncodingsThatDoNotApply) {
  TrainingOptions o = QuickAdam();
  EmulatorEncoding encoding;
  encoding.straight_flag = true;
  absl::Status s =
      ValidateEmulatorTraining(*StandardEmulatorSpec("en1"), encoding, o);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("training.encoding.straight_flag"));
  EXPECT_EQ(TrainEmulator(*StandardEmulatorSpec("en1"), encoding, o, nullptr,
                          TrainingHooks{})
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
  o = QuickAdam();
  encoding = EmulatorEncoding();
  encoding.form = EmulatorForm::kPerSensor;
  o.algorithm = Algorithm::kOnlineFresh;
  s = ValidateEmulatorTraining(*StandardEmulatorSpec("en1"), encoding, o);
  EXPECT_THAT(s.message(), HasSubstr("training.encoding.form"));
  o.algorithm = Algorithm::kAdam;
  o.hidden_units = 0;
  s = ValidateEmulatorTraining(*StandardEmulatorSpec("en1"), encoding, o);
  EXPECT_THAT(s.message(), HasSubstr("training.hidden_units"));
}

}  // namespace
}  // namespace roboemu

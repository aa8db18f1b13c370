#include "core/emulator/presets.h"

#include <algorithm>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/emulator_training.h"
#include "core/emulator/patterns.h"
#include "core/training/metrics.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

TEST(PresetsTest, AllNamedPresetsExistAndValidate) {
  const std::set<std::string> expected = {
      "en1v1",  "en1v2",    "en1v3",    "en1v4",    "en1v5",    "en1v6",
      "en1v7",  "en1v8",    "en1v10",   "en2v1",    "en3v1",    "en4v1",
      "dyn1v1", "best_en1", "best_en2", "best_en3", "best_en4", "best_dyn1"};
  std::set<std::string> names;
  for (const Preset& p : AllPresets()) {
    EXPECT_TRUE(names.insert(p.name).second) << "duplicate " << p.name;
    EXPECT_TRUE(ValidateTrainingOptions(p.options).ok())
        << p.name << ": " << ValidateTrainingOptions(p.options);
    EXPECT_TRUE(StandardEmulatorSpec(p.emulator).ok()) << p.name;
    EXPECT_FALSE(p.description.empty()) << p.name;
  }
  EXPECT_EQ(names, expected);
}

TEST(PresetsTest, FindPreset) {
  absl::StatusOr<Preset> p = FindPreset("en1v10");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->emulator, "en1");
  const absl::Status missing = FindPreset("en1v9").status();
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_NE(missing.message().find("en1v9"), std::string::npos);
}

TEST(PresetsTest, SeedSeriesIsCumulative) {
  auto get = [](const char* name) { return FindPreset(name)->options; };
  EXPECT_EQ(get("en1v1").algorithm, Algorithm::kOnlineFresh);
  EXPECT_EQ(FindPreset("en1v1")->emulator, "en1_wide");
  EXPECT_EQ(get("en1v1").target_rms_pct, 0.0);
  EXPECT_GT(get("en1v2").target_rms_pct, 0.0);
  EXPECT_EQ(FindPreset("en1v2")->emulator, "en1");
  EXPECT_EQ(get("en1v3").algorithm, Algorithm::kOnlineCycled);
  EXPECT_EQ(get("en1v3").training_patterns, 10 * get("en1v3").hidden_units);
  EXPECT_EQ(get("en1v4").algorithm, Algorithm::kBatch);
  EXPECT_EQ(get("en1v4").learning_rate_hidden,
            get("en1v4").learning_rate_output);
  EXPECT_NE(get("en1v5").learning_rate_hidden,
            get("en1v5").learning_rate_output);
  EXPECT_FALSE(get("en1v5").adaptive_rates);
  EXPECT_TRUE(get("en1v6").adaptive_rates);
  EXPECT_FALSE(get("en1v6").reverse_bad_steps);
  EXPECT_TRUE(get("en1v7").reverse_bad_steps);
  EXPECT_TRUE(get("en1v7").adaptive_rates);
  EXPECT_EQ(get("en1v7").momentum, 0.0);
  EXPECT_GT(get("en1v8").momentum, 0.0);
  EXPECT_FALSE(get("en1v8").weight_noise);
  EXPECT_TRUE(get("en1v10").weight_noise);
  for (const char* name : {"en1v4", "en1v5", "en1v6", "en1v7", "en1v8"}) {
    EXPECT_EQ(get(name).max_cycles, 10000) << name;
  }
  // Table 4.1 cycle counts.
  EXPECT_EQ(get("en1v10").max_cycles, 22661);
  EXPECT_EQ(get("en2v1").max_cycles, 65366);
  EXPECT_EQ(get("en3v1").max_cycles, 63242);
  EXPECT_EQ(get("en4v1").max_cycles, 54801);
  EXPECT_EQ(get("dyn1v1").max_cycles, 118088);
  EXPECT_EQ(get("dyn1v1").hidden_units, 20);
  for (const char* name : {"en2v1", "en3v1", "en4v1", "dyn1v1"}) {
    TrainingOptions o = get(name);
    const TrainingOptions ref = get("en1v10");
    EXPECT_EQ(o.algorithm, ref.algorithm) << name;
    EXPECT_EQ(o.weight_noise, ref.weight_noise) << name;
    EXPECT_EQ(o.momentum, ref.momentum) << name;
    EXPECT_EQ(o.reverse_bad_steps, ref.reverse_bad_steps) << name;
    EXPECT_EQ(o.adaptive_rates, ref.adaptive_rates) << name;
  }
}

// Every preset learns: a short run (cycles cut so each takes a second or
// two) ends well below (under 3/4 of) the constant predictor on its own
// test set. The seed's two-vehicle presets (P = 400 for 6 inputs) overfit:
// after 3000 cycles they sit near 0.7 of the baseline on fresh patterns.
// One test per preset, so each has its own time budget under the sanitizers.
class PresetTrainsTest : public ::testing::TestWithParam<std::string> {};

TEST_P(PresetTrainsTest, EndsWellBelowConstantPredictor) {
  ThreadPool pool(2);
  absl::StatusOr<Preset> preset = FindPreset(GetParam());
  ASSERT_TRUE(preset.ok()) << preset.status();
  absl::StatusOr<EmulatorSpec> spec = StandardEmulatorSpec(preset->emulator);
  ASSERT_TRUE(spec.ok()) << spec.status();
  absl::StatusOr<std::unique_ptr<EmulatorPatternSource>> source =
      EmulatorPatternSource::Create(*spec);
  ASSERT_TRUE(source.ok()) << source.status();
  TrainingOptions o = preset->options;
  o.test_patterns = 500;
  o.report_every = 1000000;
  const bool online = o.algorithm == Algorithm::kOnlineFresh ||
                      o.algorithm == Algorithm::kOnlineCycled;
  o.max_cycles = online ? 100 : 3000;
  if (o.algorithm == Algorithm::kAdam) o.max_cycles = 300;
  o.max_seconds = 0;
  if (preset->encoding.form == EmulatorForm::kPerSensor) {
    // Every pattern is num_sensors network columns: a smaller set and fewer
    // cycles keep the run as short as the others'.
    o.training_patterns = std::min(o.training_patterns, 300);
    o.max_cycles = 100;
  }
  Rng rng(o.seed);
  PatternSet train, test;
  (*source)->Draw(o.training_patterns, rng, &train);
  (*source)->Draw(o.test_patterns, rng, &test);
  const double baseline = ConstantPredictorRmsPct(train.targets, test.targets);
  // The vehicle-level measure whatever the encoding (TrainEmulator).
  absl::StatusOr<TrainingResult> r =
      TrainEmulator(*spec, preset->encoding, o, &pool, TrainingHooks{});
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_LT(r->test_rms_pct, 0.75 * baseline)
      << "baseline " << baseline << " %, " << r->cycles << " cycles";
}

std::vector<std::string> PresetNames() {
  std::vector<std::string> names;
  for (const Preset& preset : AllPresets()) names.push_back(preset.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllPresets, PresetTrainsTest,
                         ::testing::ValuesIn(PresetNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
}  // namespace roboemu

#include "core/emulator/presets.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/emulator/encoding.h"

namespace roboemu {
namespace {

Preset Make(std::string name, std::string emulator, std::string description,
            const TrainingOptions& options,
            const EmulatorEncoding& encoding = EmulatorEncoding()) {
  return Preset{std::move(name), std::move(emulator), std::move(description),
                options, encoding};
}

// en1v10's options moved to another emulator (docs/model.md §8).
Preset Transfer(const TrainingOptions& en1v10, std::string name,
                std::string emulator, int hidden, int64_t cycles) {
  TrainingOptions o = en1v10;
  o.hidden_units = hidden;
  o.training_patterns = 10 * hidden;
  o.max_cycles = cycles;
  return Make(std::move(name), emulator,
              absl::StrCat("en1v10's algorithm on ", emulator, ": ", hidden,
                           " hidden, P = ", 10 * hidden, ", max_cycles ",
                           cycles, " (seed Table 4.1)"),
              o);
}

// Our best recipes: Adam with a halving rate on an encoding that
// removes what a plain whole-vehicle network cannot fit (the heading's jump
// at +/-pi, the dynamics' jump at angle 0) and, for the sensors, one shared
// per-sensor network that every pattern teaches num_sensors times.
struct BestRecipe {
  EmulatorEncoding encoding;
  int hidden_units;
  int hidden_layers;
  int training_patterns;
  int minibatches;
  int64_t decay_cycles;  // the rate halves every this many cycles
  double max_seconds;
  double target_rms_pct = 0.0;  // training rms_pct that ends the run early
  double learning_rate = 3e-3;  // Adam's, before the halvings
};

Preset Best(std::string name, std::string emulator, const BestRecipe& r) {
  TrainingOptions o;
  o.algorithm = Algorithm::kAdam;
  o.hidden_units = r.hidden_units;
  o.hidden_layers = r.hidden_layers;
  o.training_patterns = r.training_patterns;
  o.hidden_init_scale = 2.0;
  o.output_init_range = 0.05;
  o.adam_learning_rate = r.learning_rate;
  o.adam_decay = 0.5;
  o.adam_decay_cycles = r.decay_cycles;
  o.adam_min_learning_rate = 1e-5;
  o.adam_minibatches = r.minibatches;
  o.max_cycles = 1'000'000;  // in practice the time budget ends the run
  o.max_seconds = r.max_seconds;
  o.target_rms_pct = r.target_rms_pct;
  o.report_every = 20;
  return Make(
      std::move(name), emulator,
      absl::StrCat(DescribeEncoding(r.encoding), "; ", r.hidden_layers, " x ",
                   r.hidden_units, " tanh, P = ", r.training_patterns,
                   ", Adam lr ", r.learning_rate, " x0.5 every ",
                   r.decay_cycles, " cycles (floor 1e-5), ", r.minibatches,
                   " minibatches, Nguyen-Widrow x2, output init 0.05, ",
                   r.max_seconds, " s",
                   r.target_rms_pct > 0
                       ? absl::StrCat(" or training rms_pct ", r.target_rms_pct)
                       : ""),
      o, r.encoding);
}

// Every jump of docs/model.md §4 an input: the walls' flags, and with obstacles
// their pose relative to the beam and their flags. With obstacles the
// network reads the walls and the vehicles apart (the split form): at equal
// time it reached a third lower test error on en3 and en4.
EmulatorEncoding PerSensor(bool obstacles) {
  EmulatorEncoding e;
  e.form = obstacles ? EmulatorForm::kPerSensorSplit : EmulatorForm::kPerSensor;
  e.heading_cos_sin = true;
  e.relative_obstacles = obstacles;
  e.wall_flags = true;
  e.obstacle_flags = obstacles;
  return e;
}

EmulatorEncoding StraightFlag() {
  EmulatorEncoding e;
  e.straight_flag = true;
  return e;
}

std::vector<Preset> BuildPresets() {
  std::vector<Preset> presets;
  TrainingOptions o;
  o.algorithm = Algorithm::kOnlineFresh;
  o.hidden_units = 40;
  o.training_patterns = 400;
  o.learning_rate_hidden = 0.02;
  o.learning_rate_output = 0.02;
  o.max_cycles = 2000;
  presets.push_back(Make("en1v1", "en1_wide",
                         "online on fresh patterns, wide range, rates 0.02, "
                         "2000 cycles of 400 patterns, 40 hidden",
                         o));
  o.target_rms_pct = 1.0;
  presets.push_back(
      Make("en1v2", "en1", "en1v1 + stop at train rms 1.0 %, en1 range", o));
  o.algorithm = Algorithm::kOnlineCycled;
  presets.push_back(
      Make("en1v3", "en1", "en1v2 + fixed set of P = 400 patterns cycled", o));
  o.algorithm = Algorithm::kBatch;
  o.learning_rate_hidden = 0.15;
  o.learning_rate_output = 0.15;
  o.max_cycles = 10000;
  presets.push_back(Make("en1v4", "en1",
                         "en1v3 + batch, rates 0.15 on the mean gradient, "
                         "10000 cycles",
                         o));
  o.learning_rate_hidden = 0.5;
  o.learning_rate_output = 0.1;
  presets.push_back(
      Make("en1v5", "en1", "en1v4 + layer rates: hidden 0.5, output 0.1", o));
  o.adaptive_rates = true;
  o.rate_increase = 1.05;
  o.rate_decrease = 0.7;
  presets.push_back(
      Make("en1v6", "en1", "en1v5 + adaptive rates x1.05 up, x0.7 down", o));
  o.reverse_bad_steps = true;
  presets.push_back(
      Make("en1v7", "en1", "en1v6 + reversal of bad steps (rates x0.7)", o));
  o.momentum = 0.9;
  presets.push_back(Make("en1v8", "en1", "en1v7 + momentum 0.9", o));
  o.weight_noise = true;
  o.stall_cycles = 200;
  o.stall_relative_improvement = 1e-3;
  o.noise_scale = 0.01;
  o.max_cycles = 22661;
  presets.push_back(Make("en1v10", "en1",
                         "en1v8 + noise std-dev 0.01 after 200 cycles "
                         "without 0.1 % improvement, best kept, "
                         "22661 cycles",
                         o));
  const TrainingOptions en1v10 = o;
  presets.push_back(Transfer(en1v10, "en2v1", "en2", 40, 65366));
  presets.push_back(Transfer(en1v10, "en3v1", "en3", 40, 63242));
  presets.push_back(Transfer(en1v10, "en4v1", "en4", 40, 54801));
  presets.push_back(Transfer(en1v10, "dyn1v1", "dyn1", 20, 118088));

  // Minibatches of 500 vehicles (17,000 sensor patterns): a larger set
  // costs no more per update and overfits less. Without obstructing
  // vehicles, twice the updates (250 vehicles each) at twice the rate did
  // better at 30, 180 and 600 s.
  presets.push_back(
      Best("best_en1", "en1",
           {PerSensor(false), 64, 2, 24000, 96, 200, 540, 0.0, 6e-3}));
  presets.push_back(
      Best("best_en2", "en2",
           {PerSensor(false), 64, 2, 24000, 96, 200, 540, 0.0, 6e-3}));
  presets.push_back(
      Best("best_en3", "en3", {PerSensor(true), 96, 2, 16000, 32, 200, 540}));
  presets.push_back(
      Best("best_en4", "en4", {PerSensor(true), 96, 2, 16000, 32, 200, 540}));
  presets.push_back(Best("best_dyn1", "dyn1",
                         {StraightFlag(), 64, 2, 8000, 16, 3000, 90, 0.05}));
  return presets;
}

}  // namespace

const std::vector<Preset>& AllPresets() {
  static const std::vector<Preset>* const presets =
      new std::vector<Preset>(BuildPresets());
  return *presets;
}

absl::StatusOr<Preset> FindPreset(absl::string_view name) {
  for (const Preset& preset : AllPresets()) {
    if (preset.name == name) return preset;
  }
  return absl::NotFoundError(absl::StrCat("preset \"", name, "\" not found"));
}

}  // namespace roboemu

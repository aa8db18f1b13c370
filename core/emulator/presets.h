// Named training recipes: the seed's series (docs/model.md §8, the seed's
// Table 3.1) and our best quick recipes. The table is immutable.
//
// Seed series (cumulative options of one trainer; every preset not listed as
// changing a value keeps the previous preset's value):
//   en1v1  online on fresh patterns (kOnlineFresh), emulator "en1_wide",
//          fixed rates 0.02 (both layers), no target, max_cycles 2000,
//          P = 400 per cycle, 40 hidden, float, Nguyen-Widrow x1, output
//          init +/-0.1.
//   en1v2  + target_rms_pct 1.0 (the seed's ~1% goal), emulator "en1".
//   en1v3  + kOnlineCycled: a fixed set of P = 10 x hidden = 400 patterns.
//   en1v4  + kBatch: rates 0.15 on the mean gradient, max_cycles 10000.
//   en1v5  + layer rates: hidden 0.5, output 0.1.
//   en1v6  + adaptive rates (x1.05 after a lower E, x0.7 after a higher).
//   en1v7  + reversal of bad steps (weights restored, rates x0.7).
//   en1v8  + momentum 0.9.
//   en1v10 + weight noise (std-dev 0.01) after 200 cycles without a 0.1 %
//          improvement, best weights kept; max_cycles 22661 (Table 4.1).
//   en2v1, en3v1, en4v1, dyn1v1: en1v10's options on "en2", "en3", "en4",
//          "dyn1" (dyn1: 20 hidden, P = 200); max_cycles 65366, 63242,
//          54801, 118088 (Table 4.1).
// Best recipes best_en1 ... best_dyn1: Adam with a halving rate,
// Nguyen-Widrow x2, ended by a time budget; the sensors emulators as one
// shared per-sensor network of 2 x 64 (en1, en2) or 2 x 96 tanh units (en3,
// en4: obstacles relative to the sensor), cos/sin headings; dyn1 as a
// whole-vehicle 2 x 64 network with the straight-motion flag. Each preset's
// description names every value.
#ifndef ROBOEMU_CORE_EMULATOR_PRESETS_H_
#define ROBOEMU_CORE_EMULATOR_PRESETS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/emulator/encoding.h"
#include "core/training/trainer.h"

namespace roboemu {

struct Preset {
  std::string name;         // e.g. "en1v10"
  std::string emulator;     // "en1", "en1_wide", "en2", "en3", "en4", "dyn1"
  std::string description;  // one line naming every non-default value
  TrainingOptions options;
  EmulatorEncoding encoding;  // the seed's unless a best recipe's
};

// Returns every preset, seed series first. Thread-safe; built once.
const std::vector<Preset>& AllPresets();

// Returns the preset called `name`, or NotFound naming it.
absl::StatusOr<Preset> FindPreset(absl::string_view name);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_EMULATOR_PRESETS_H_

// Training an emulator with any encoding (core/emulator/encoding.h): picks the
// pattern source for the encoding and reports the result at vehicle
// level whatever the form.
#ifndef ROBOEMU_CORE_EMULATOR_EMULATOR_TRAINING_H_
#define ROBOEMU_CORE_EMULATOR_EMULATOR_TRAINING_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/encoding.h"
#include "core/training/trainer.h"

namespace roboemu {

class ThreadPool;

// Returns OK if `options` can train an emulator of `spec` (a valid spec)
// with `encoding`,
// else InvalidArgument naming the field under "training.", e.g.
// "training.encoding.straight_flag: only for dynamics emulators".
absl::Status ValidateEmulatorTraining(const EmulatorSpec& spec,
                                      const EmulatorEncoding& encoding,
                                      const TrainingOptions& options);

// Trains an emulator of `spec`: the seed's encoding on EmulatorPatternSource
// (exactly as Train on it always did), any other on EncodedPatternSource.
// For the per-sensor forms the network has one output (two for the split
// form, whose every rms_pct measures the combined reading); the result's
// test_rms_pct_per_output is then recomputed at vehicle level (one value
// per sensor) by querying the trained emulator on the vehicle-level test
// set (the same seed and draws as the trainer's), so it always has
// NumOutputs(spec) entries. Publish the network with
// TrainedEmulator::Create(spec, encoding, result.network).
absl::StatusOr<TrainingResult> TrainEmulator(const EmulatorSpec& spec,
                                             const EmulatorEncoding& encoding,
                                             const TrainingOptions& options,
                                             ThreadPool* pool,
                                             const TrainingHooks& hooks);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_EMULATOR_EMULATOR_TRAINING_H_

#include "core/emulator/emulator_training.h"

#include <memory>

#include "absl/strings/str_cat.h"
#include "core/base/random.h"
#include "core/base/status_macros.h"
#include "core/emulator/encoding.h"
#include "core/emulator/patterns.h"
#include "core/emulator/sensor_patterns.h"
#include "core/emulator/trained_emulator.h"
#include "core/training/metrics.h"

namespace roboemu {
namespace {

// Replaces the per-output test errors of a per-sensor result (one network
// output) by the vehicle-level ones.
absl::Status VehicleLevelTestErrors(const EmulatorSpec& spec,
                                    const EmulatorEncoding& encoding,
                                    const TrainingOptions& options,
                                    const EmulatorPatternSource& vehicle,
                                    TrainingResult* result) {
  if (options.test_patterns == 0) {
    result->test_rms_pct_per_output.resize(0);
    return absl::OkStatus();
  }
  // Train's draw order: the training set, then the test set.
  Rng rng(options.seed);
  MatrixXd inputs, targets;
  vehicle.DrawPhysical(options.training_patterns, rng, &inputs, &targets);
  vehicle.DrawPhysical(options.test_patterns, rng, &inputs, &targets);
  ASSIGN_OR_RETURN(std::shared_ptr<const TrainedEmulator> emulator,
                   TrainedEmulator::Create(spec, encoding, result->network));
  MatrixXd outputs;
  RETURN_IF_ERROR(emulator->Query(inputs.transpose(), &outputs, nullptr));
  const LinearScaling& scaling = vehicle.output_scaling();
  result->test_rms_pct_per_output = RmsPctPerOutput(
      scaling.ToScaled(targets), scaling.ToScaled(outputs.transpose()));
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateEmulatorTraining(const EmulatorSpec& spec,
                                      const EmulatorEncoding& encoding,
                                      const TrainingOptions& options) {
  RETURN_IF_ERROR(ValidateTrainingOptions(options));
  const absl::Status fits = ValidateEncoding(spec, encoding);
  if (!fits.ok()) {
    return absl::Status(fits.code(), absl::StrCat("training.", fits.message()));
  }
  // A fresh draw of P patterns per cycle would expand again: the per-sensor
  // form trains on a fixed set.
  if (IsPerSensorForm(encoding.form) &&
      options.algorithm == Algorithm::kOnlineFresh) {
    return absl::InvalidArgumentError(absl::StrCat(
        "training.encoding.form: ", EmulatorFormName(encoding.form),
        " needs a fixed training set, got algorithm online_fresh"));
  }
  return absl::OkStatus();
}

absl::StatusOr<TrainingResult> TrainEmulator(const EmulatorSpec& spec,
                                             const EmulatorEncoding& encoding,
                                             const TrainingOptions& options,
                                             ThreadPool* pool,
                                             const TrainingHooks& hooks) {
  RETURN_IF_ERROR(ValidateEmulatorSpec(spec));
  RETURN_IF_ERROR(ValidateEmulatorTraining(spec, encoding, options));
  if (IsSeedEncoding(encoding)) {
    ASSIGN_OR_RETURN(std::unique_ptr<EmulatorPatternSource> source,
                     EmulatorPatternSource::Create(spec));
    return Train(*source, options, pool, hooks);
  }
  ASSIGN_OR_RETURN(std::unique_ptr<EncodedPatternSource> source,
                   EncodedPatternSource::Create(spec, encoding));
  ASSIGN_OR_RETURN(TrainingResult result, Train(*source, options, pool, hooks));
  if (IsPerSensorForm(encoding.form)) {
    RETURN_IF_ERROR(VehicleLevelTestErrors(spec, encoding, options,
                                           source->vehicle_source(), &result));
  }
  return result;
}

}  // namespace roboemu

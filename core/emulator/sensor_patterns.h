// Pattern sources for encoded emulators (core/emulator/encoding.h), including
// the per-sensor form.
#ifndef ROBOEMU_CORE_EMULATOR_SENSOR_PATTERNS_H_
#define ROBOEMU_CORE_EMULATOR_SENSOR_PATTERNS_H_

#include <memory>

#include "absl/status/statusor.h"
#include "core/base/random.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/encoding.h"
#include "core/emulator/patterns.h"
#include "core/nn/pattern_source.h"

namespace roboemu {

// Draws vehicle patterns exactly as EmulatorPatternSource does (same Rng
// use, same physical inputs and targets) and hands the trainer the
// encoding's features:
// - whole-vehicle form: one column per pattern, targets as before;
// - per-sensor form: each pattern expands into num_sensors columns, column
//   p * num_sensors + s holding sensor s's features and, as its one target,
//   its scaled reading. Draw(count) then returns count * num_sensors
//   columns, and the mean over them of the squared error is the
//   vehicle-level mean over patterns and outputs: rms_pct is the same
//   measure.
// - per-sensor split form: the same columns with two targets, the beam's
//   scaled readings among the walls alone and among the obstructing
//   vehicles alone, and as `measured` value the scaled reading itself; the
//   readout combines the network's two outputs into the reading
//   (CombineSplitReadings), so rms_pct is again the same measure.
// Immutable; Draw() is thread-safe with a per-caller Rng.
class EncodedPatternSource : public PatternSource {
 public:
  // Returns InvalidArgument for an invalid spec or encoding.
  static absl::StatusOr<std::unique_ptr<EncodedPatternSource>> Create(
      const EmulatorSpec& spec, const EmulatorEncoding& encoding);

  int num_inputs() const override { return encoder_.num_features(); }
  int num_outputs() const override { return encoder_.num_network_outputs(); }
  const FeatureEncoder& encoder() const { return encoder_; }
  // The vehicle-level source whose draws this one encodes.
  const EmulatorPatternSource& vehicle_source() const { return *vehicle_; }

  void Draw(int count, Rng& rng, PatternSet* out) const override;
  const OutputReadout* readout() const override {
    return encoder_.encoding().form == EmulatorForm::kPerSensorSplit
               ? &split_readout_
               : nullptr;
  }

 private:
  EncodedPatternSource(std::unique_ptr<EmulatorPatternSource> vehicle,
                       FeatureEncoder encoder);

  // Combines the split form's two outputs into the reading.
  class SplitReadout : public OutputReadout {
   public:
    int num_measured() const override { return 1; }
    void Read(const MatrixXd& outputs, MatrixXd* measured) const override;
  };

  // Constant after construction.
  std::unique_ptr<EmulatorPatternSource> vehicle_;
  FeatureEncoder encoder_;
  SplitReadout split_readout_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_EMULATOR_SENSOR_PATTERNS_H_

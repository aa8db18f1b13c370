#include "core/emulator/sensor_patterns.h"

#include <utility>

#include "core/base/status_macros.h"

namespace roboemu {

EncodedPatternSource::EncodedPatternSource(
    std::unique_ptr<EmulatorPatternSource> vehicle, FeatureEncoder encoder)
    : vehicle_(std::move(vehicle)), encoder_(std::move(encoder)) {}

absl::StatusOr<std::unique_ptr<EncodedPatternSource>>
EncodedPatternSource::Create(const EmulatorSpec& spec,
                             const EmulatorEncoding& encoding) {
  ASSIGN_OR_RETURN(std::unique_ptr<EmulatorPatternSource> vehicle,
                   EmulatorPatternSource::Create(spec));
  ASSIGN_OR_RETURN(FeatureEncoder encoder,
                   FeatureEncoder::Create(spec, encoding));
  return std::unique_ptr<EncodedPatternSource>(
      new EncodedPatternSource(std::move(vehicle), std::move(encoder)));
}

void EncodedPatternSource::Draw(int count, Rng& rng, PatternSet* out) const {
  MatrixXd inputs, targets;
  vehicle_->DrawPhysical(count, rng, &inputs, &targets);
  encoder_.Encode(inputs, &out->inputs);
  const MatrixXd scaled = vehicle_->output_scaling().ToScaled(targets);
  // Column-major num_sensors x count is, read as one row, exactly the
  // per-sensor column order p * num_sensors + s.
  out->targets = Eigen::Map<const MatrixXd>(
      scaled.data(), encoder_.num_network_outputs(),
      scaled.size() / encoder_.num_network_outputs());
}

}  // namespace roboemu

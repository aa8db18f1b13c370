#include "core/emulator/sensor_patterns.h"

#include <utility>

#include "core/base/status_macros.h"
#include "core/world/sensors.h"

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

void EncodedPatternSource::SplitReadout::Read(const MatrixXd& outputs,
                                              MatrixXd* measured) const {
  measured->resize(1, outputs.cols());
  for (Eigen::Index c = 0; c < outputs.cols(); ++c) {
    (*measured)(0, c) = CombineSplitReadings(outputs(0, c), outputs(1, c));
  }
}

void EncodedPatternSource::Draw(int count, Rng& rng, PatternSet* out) const {
  MatrixXd inputs, targets;
  vehicle_->DrawPhysical(count, rng, &inputs, &targets);
  encoder_.Encode(inputs, &out->inputs);
  const LinearScaling& scaling = vehicle_->output_scaling();
  const MatrixXd scaled = scaling.ToScaled(targets);
  if (encoder_.encoding().form != EmulatorForm::kPerSensorSplit) {
    // Column-major num_sensors x count is, read as one row, exactly the
    // per-sensor column order p * num_sensors + s.
    out->targets = Eigen::Map<const MatrixXd>(
        scaled.data(), encoder_.num_network_outputs(),
        scaled.size() / encoder_.num_network_outputs());
    out->measured.resize(0, 0);
    return;
  }
  // The split form: the same column order, one row per part. The readings
  // scale as x / R, so the combination of the scaled parts is the scaled
  // reading.
  MatrixXd walls(targets.rows(), count), vehicles(targets.rows(), count);
  vehicle_->sensor_model()->ComputeSplitReadingsBatch(inputs, walls, vehicles);
  const MatrixXd scaled_walls = scaling.ToScaled(walls);
  const MatrixXd scaled_vehicles = scaling.ToScaled(vehicles);
  const Eigen::Index columns = scaled.size();
  out->targets.resize(2, columns);
  out->targets.row(0) =
      Eigen::Map<const Eigen::RowVectorXd>(scaled_walls.data(), columns);
  out->targets.row(1) =
      Eigen::Map<const Eigen::RowVectorXd>(scaled_vehicles.data(), columns);
  out->measured = Eigen::Map<const Eigen::RowVectorXd>(scaled.data(), columns);
}

}  // namespace roboemu

#include "core/emulator/patterns.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"

namespace roboemu {

EmulatorPatternSource::EmulatorPatternSource(
    EmulatorSpec spec, LinearScaling input_scaling,
    LinearScaling output_scaling, std::unique_ptr<SensorModel> sensors)
    : spec_(std::move(spec)),
      input_scaling_(std::move(input_scaling)),
      output_scaling_(std::move(output_scaling)),
      sensors_(std::move(sensors)),
      num_inputs_(NumInputs(spec_)),
      num_outputs_(NumOutputs(spec_)) {}

absl::StatusOr<std::unique_ptr<EmulatorPatternSource>>
EmulatorPatternSource::Create(const EmulatorSpec& spec) {
  RETURN_IF_ERROR(ValidateEmulatorSpec(spec));
  std::unique_ptr<SensorModel> sensors;
  if (spec.kind == EmulatorKind::kSensors) {
    ASSIGN_OR_RETURN(SensorModel model,
                     SensorModel::Create(spec.vehicle, spec.environment));
    sensors = std::make_unique<SensorModel>(std::move(model));
  }
  return std::unique_ptr<EmulatorPatternSource>(new EmulatorPatternSource(
      spec, InputScaling(spec), OutputScaling(spec), std::move(sensors)));
}

void EmulatorPatternSource::DrawPhysical(int count, Rng& rng, MatrixXd* inputs,
                                         MatrixXd* targets) const {
  inputs->resize(num_inputs_, count);
  targets->resize(num_outputs_, count);
  if (spec_.kind == EmulatorKind::kDynamics) {
    // docs/model.md §6 dyn1: go and turn from their two values, angle exactly 0
    // with probability zero_angle_probability.
    for (int p = 0; p < count; ++p) {
      Control c;
      c.go = UniformUnit(rng) < 0.5 ? 0 : 1;
      c.turn = UniformUnit(rng) < 0.5 ? -1 : 1;
      c.angle = UniformUnit(rng) < spec_.zero_angle_probability
                    ? 0.0
                    : Uniform(rng, 0.0, spec_.dynamics.max_steer);
      const Movement m = ComputeMovement(spec_.dynamics, c);
      inputs->col(p) << c.go, c.turn, c.angle;
      targets->col(p) << m.forward, m.left, m.dtheta;
    }
    return;
  }
  // docs/model.md §6: every input independent and uniform in its range.
  for (int p = 0; p < count; ++p) {
    (*inputs)(0, p) = Uniform(rng, spec_.x.lo, spec_.x.hi);
    (*inputs)(1, p) = Uniform(rng, spec_.y.lo, spec_.y.hi);
    (*inputs)(2, p) = Uniform(rng, spec_.theta.lo, spec_.theta.hi);
    for (int k = 0; k < spec_.num_obstacles; ++k) {
      (*inputs)(3 + 3 * k, p) =
          Uniform(rng, spec_.obstacle_x.lo, spec_.obstacle_x.hi);
      (*inputs)(4 + 3 * k, p) =
          Uniform(rng, spec_.obstacle_y.lo, spec_.obstacle_y.hi);
      (*inputs)(5 + 3 * k, p) =
          Uniform(rng, spec_.obstacle_theta.lo, spec_.obstacle_theta.hi);
    }
  }
  sensors_->ComputeReadingsBatch(*inputs, *targets);
}

void EmulatorPatternSource::Draw(int count, Rng& rng, PatternSet* out) const {
  MatrixXd inputs, targets;
  DrawPhysical(count, rng, &inputs, &targets);
  out->inputs = input_scaling_.ToScaled(inputs);
  out->targets = output_scaling_.ToScaled(targets);
}

absl::Status ComputeModelOutputs(const EmulatorSpec& spec,
                                 const Eigen::Ref<const MatrixXd>& inputs,
                                 MatrixXd* outputs) {
  RETURN_IF_ERROR(ValidateEmulatorSpec(spec));
  if (inputs.rows() != NumInputs(spec)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "inputs: must have %d rows, got %d", NumInputs(spec), inputs.rows()));
  }
  outputs->resize(NumOutputs(spec), inputs.cols());
  if (spec.kind == EmulatorKind::kSensors) {
    ASSIGN_OR_RETURN(SensorModel model,
                     SensorModel::Create(spec.vehicle, spec.environment));
    model.ComputeReadingsBatch(inputs, *outputs);
    return absl::OkStatus();
  }
  for (Eigen::Index p = 0; p < inputs.cols(); ++p) {
    Control c;
    c.go = static_cast<int>(std::lround(inputs(0, p)));
    c.turn = static_cast<int>(std::lround(inputs(1, p)));
    c.angle = inputs(2, p);
    if (c.go != inputs(0, p) || c.turn != inputs(1, p)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "inputs[%d]: go and turn must be integers, got %g, %g", p,
          inputs(0, p), inputs(1, p)));
    }
    RETURN_IF_ERROR(ValidateControl(spec.dynamics, c));
    const Movement m = ComputeMovement(spec.dynamics, c);
    outputs->col(p) << m.forward, m.left, m.dtheta;
  }
  return absl::OkStatus();
}

}  // namespace roboemu

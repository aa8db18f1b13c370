// Pattern sources drawing from the analytical models (docs/model.md §6).
#ifndef ROBOEMU_CORE_EMULATOR_PATTERNS_H_
#define ROBOEMU_CORE_EMULATOR_PATTERNS_H_

#include <memory>

#include "absl/status/statusor.h"
#include "core/base/eigen.h"
#include "core/base/random.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/scaling.h"
#include "core/nn/pattern_source.h"
#include "core/world/sensors.h"

namespace roboemu {

// Draws emulator patterns: every input independent and uniform in its range
// (dyn1: go and turn uniform over their two values, angle exactly 0 with
// probability zero_angle_probability, else uniform in [0, max_steer]);
// targets from the analytical model. Immutable; Draw() is thread-safe with
// a per-caller Rng.
class EmulatorPatternSource : public PatternSource {
 public:
  // Returns InvalidArgument for an invalid spec.
  static absl::StatusOr<std::unique_ptr<EmulatorPatternSource>> Create(
      const EmulatorSpec& spec);

  int num_inputs() const override { return num_inputs_; }
  int num_outputs() const override { return num_outputs_; }
  const EmulatorSpec& spec() const { return spec_; }
  const LinearScaling& input_scaling() const { return input_scaling_; }
  const LinearScaling& output_scaling() const { return output_scaling_; }
  // The sensor model the targets come from; null for dynamics.
  const SensorModel* sensor_model() const { return sensors_.get(); }

  // Replaces *out with `count` patterns scaled to [-1, 1].
  void Draw(int count, Rng& rng, PatternSet* out) const override;
  // Same draws (same order of rng use) in physical units:
  // inputs num_inputs x count, targets num_outputs x count.
  void DrawPhysical(int count, Rng& rng, MatrixXd* inputs,
                    MatrixXd* targets) const;

 private:
  EmulatorPatternSource(EmulatorSpec spec, LinearScaling input_scaling,
                        LinearScaling output_scaling,
                        std::unique_ptr<SensorModel> sensors);

  // Constant after construction.
  EmulatorSpec spec_;
  LinearScaling input_scaling_;
  LinearScaling output_scaling_;
  std::unique_ptr<SensorModel> sensors_;  // null for dynamics
  int num_inputs_;
  int num_outputs_;
};

// Computes the analytical model's physical targets for physical inputs
// (num_inputs x P -> num_outputs x P). The spec must be valid.
absl::Status ComputeModelOutputs(const EmulatorSpec& spec,
                                 const Eigen::Ref<const MatrixXd>& inputs,
                                 MatrixXd* outputs);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_EMULATOR_PATTERNS_H_

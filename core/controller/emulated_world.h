// The training world of trained emulators (docs/model.md §10): a sensor
// emulator's readings (en1-like: one vehicle; en3-like: one obstructing
// vehicle) and a dynamics emulator's movements, with the exact Jacobians of
// TrainedEmulator::Query.
#ifndef ROBOEMU_CORE_CONTROLLER_EMULATED_WORLD_H_
#define ROBOEMU_CORE_CONTROLLER_EMULATED_WORLD_H_

#include <memory>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "core/controller/analytical_world.h"
#include "core/controller/task.h"
#include "core/controller/training_world.h"
#include "core/emulator/trained_emulator.h"

namespace roboemu {

// Queries stay inside the sensor emulator's pattern ranges, where it was
// trained:
// - When every wall's normal is along y (the straight wall), readings do
//   not change when the whole scene slides along x (docs/model.md §3), so
//   the scene is slid: a single vehicle to the middle of the x range; with
//   an obstructing vehicle at dx = x_other - x_main, the main vehicle to
//   mid - dx/2 and the other to mid + dx/2. dx is clamped to the widest
//   offset both ranges hold (6 m for en3); farther apart, the vehicles are
//   beyond each other's sensors (sensor range plus body sizes, 7.1 m at
//   the defaults) for roughly parallel headings, and the clamp makes d/d dx
//   zero there.
// - Otherwise x, and always y, are clamped into the range, with a zero
//   derivative outside it.
// Headings cover the whole circle and are passed as they are. Immutable;
// thread-safe.
class EmulatedWorld : public TrainingWorld {
 public:
  // Returns InvalidArgument unless `sensors` is a sensors emulator of the
  // task's environment and number of sensors with task.vehicles.size() - 1
  // (0 or 1) obstructing vehicles, and `dynamics` a dynamics emulator.
  // Either may be null: the analytical model (AnalyticalWorld at its
  // default options) then stands in for it.
  static absl::StatusOr<EmulatedWorld> Create(
      const Task& task, std::shared_ptr<const TrainedEmulator> sensors,
      std::shared_ptr<const TrainedEmulator> dynamics);

  int num_sensors() const override {
    return sensors_ != nullptr ? sensors_->num_outputs()
                               : analytical_->num_sensors();
  }
  absl::Status Readings(absl::Span<const Pose> poses, int vehicles,
                        MatrixXd* readings,
                        std::vector<MatrixXd>* jacobians) const override;
  absl::Status Movements(absl::Span<const Control> controls,
                         MatrixXd* movements, MatrixXd* d_angle) const override;

 private:
  EmulatedWorld(std::shared_ptr<const TrainedEmulator> sensors,
                std::shared_ptr<const TrainedEmulator> dynamics,
                std::optional<AnalyticalWorld> analytical, int vehicles,
                bool slide_along_x);

  // Constant after construction.
  std::shared_ptr<const TrainedEmulator> sensors_;
  std::shared_ptr<const TrainedEmulator> dynamics_;
  // Set when either emulator is null.
  std::optional<AnalyticalWorld> analytical_;
  bool slide_along_x_;
  int vehicles_;             // 1 + the sensor emulator's obstacles
  double max_offset_ = 0.0;  // the clamp of dx
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_EMULATED_WORLD_H_

// The training world of the analytical models: readings of
// core/world/sensors.h and movements of core/world/dynamics.h, with their
// derivatives by finite differences.
#ifndef ROBOEMU_CORE_CONTROLLER_ANALYTICAL_WORLD_H_
#define ROBOEMU_CORE_CONTROLLER_ANALYTICAL_WORLD_H_

#include <vector>

#include "absl/status/statusor.h"
#include "core/controller/task.h"
#include "core/controller/training_world.h"
#include "core/world/dynamics.h"
#include "core/world/sensors.h"

namespace roboemu {

struct AnalyticalWorldOptions {
  // Step of the central differences, in metres, radians (poses) and
  // radians (angles): small against the pose scale, large against the
  // rounding of readings of order 1.
  double step = 1e-7;
  // A one-sided change of a reading larger than this over one step is a
  // jump of docs/model.md §4 (a smooth reading would need a slope of
  // jump / step = 1e4): the derivative is then taken on the other side,
  // and is 0 when both sides jump.
  double jump = 1e-3;
};

// Immutable; thread-safe.
class AnalyticalWorld : public TrainingWorld {
 public:
  // Returns InvalidArgument for an invalid task or step <= 0, jump <= 0.
  static absl::StatusOr<AnalyticalWorld> Create(
      const Task& task, const AnalyticalWorldOptions& options);

  int num_sensors() const override { return sensors_.num_sensors(); }
  absl::Status Readings(absl::Span<const Pose> poses, int vehicles,
                        MatrixXd* readings,
                        std::vector<MatrixXd>* jacobians) const override;
  // Exact movements; d_angle by central differences (one-sided within a
  // step of the straight threshold), 0 for straight controls.
  absl::Status Movements(absl::Span<const Control> controls,
                         MatrixXd* movements, MatrixXd* d_angle) const override;

 private:
  AnalyticalWorld(SensorModel sensors, const DynamicsOptions& dynamics,
                  const AnalyticalWorldOptions& options);

  // Writes vehicle `index`'s readings in `scene` (others as obstacles).
  void Read(absl::Span<const Pose> scene, int index, double* out) const;

  // Constant after construction.
  SensorModel sensors_;
  DynamicsOptions dynamics_;
  AnalyticalWorldOptions options_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_ANALYTICAL_WORLD_H_

// The differentiable world a training rollout runs in (docs/model.md §10):
// every vehicle's readings and the movement of a control, each with its
// derivatives. Two implementations: the analytical models
// (core/controller/analytical_world.h) and trained emulators
// (core/controller/emulated_world.h).
#ifndef ROBOEMU_CORE_CONTROLLER_TRAINING_WORLD_H_
#define ROBOEMU_CORE_CONTROLLER_TRAINING_WORLD_H_

#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "core/base/eigen.h"
#include "core/base/geometry.h"
#include "core/world/dynamics.h"

namespace roboemu {

// Implementations are immutable and safe for concurrent calls from any
// number of threads.
class TrainingWorld {
 public:
  virtual ~TrainingWorld() = default;

  // Readings per vehicle.
  virtual int num_sensors() const = 0;

  // `poses` holds scenes of `vehicles` vehicles each, scene after scene
  // (vehicle i of scene s at s * vehicles + i). Replaces *readings with
  // num_sensors() x poses.size(): column s * vehicles + i holds vehicle
  // i's readings, the scene's other vehicles being its obstacles. Replaces
  // *jacobians (nullable: not computed) with one matrix per column,
  // num_sensors() x (3 * vehicles): d readings / d (x, y, theta of the
  // scene's vehicle 0, then vehicle 1, ...). Returns InvalidArgument when the
  // world cannot read scenes of this many vehicles, or when a query fails.
  virtual absl::Status Readings(absl::Span<const Pose> poses, int vehicles,
                                MatrixXd* readings,
                                std::vector<MatrixXd>* jacobians) const = 0;

  // `controls` have go = 1 and angle in [0, max_steer]. Replaces
  // *movements with 3 x controls.size() (forward, left, dtheta, docs/model.md
  // §5) and *d_angle with d movement / d angle at the same controls.
  virtual absl::Status Movements(absl::Span<const Control> controls,
                                 MatrixXd* movements,
                                 MatrixXd* d_angle) const = 0;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_TRAINING_WORLD_H_

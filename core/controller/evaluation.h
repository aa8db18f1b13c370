// Evaluation of docs/model.md §10: closed-loop rollouts of start scenes on
// the analytical models (core/world/sensors.h, dynamics.h) with the exact
// control mapping, scored by the task's rule.
#ifndef ROBOEMU_CORE_CONTROLLER_EVALUATION_H_
#define ROBOEMU_CORE_CONTROLLER_EVALUATION_H_

#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/controller/steering_policy.h"
#include "core/controller/task.h"

namespace roboemu {

class ThreadPool;

struct EvaluationOptions {
  // The exact mapping's straight threshold (docs/model.md §10).
  double straight_below = kDefaultStraightBelow;
  // Scenes rolled out together, one ParallelFor chunk each.
  int chunk_scenes = 16;
  // At most this many threads of the pool (0 = all).
  int max_threads = 0;
};

struct EvaluationResult {
  int scenes = 0;
  double success_rate = 0.0;          // fraction of scenes, in [0, 1]
  double collision_rate = 0.0;        // scenes with any collision
  double mean_error = 0.0;            // mean of TaskOutcome::error
  std::vector<TaskOutcome> outcomes;  // one per scene, in order
};

// Rolls `starts` out for task.steps steps (docs/model.md §10: all vehicles
// read, act, then all poses update at once; every other vehicle is an
// obstacle; collisions are checked after every update). The rollout goes
// on after a collision. Returns one trajectory per start.
absl::StatusOr<std::vector<Trajectory>> RolloutOnModel(
    const Task& task, const SteeringPolicy& policy,
    absl::Span<const Scene> starts, const EvaluationOptions& options,
    ThreadPool* pool);

// Returns the first update k (>= 1) after which a vehicle of `trajectory`
// collides (docs/model.md §10's test), or -1 if none does.
int FirstCollisionStep(const Task& task, const Trajectory& trajectory);

// Rolls the scenes out (RolloutOnModel) and scores them. `pool` (not owned)
// may be null. Results do not depend on the number of threads. Returns
// InvalidArgument for an invalid task, an empty scene list or a scene with
// the wrong number of vehicles.
absl::StatusOr<EvaluationResult> EvaluatePolicy(
    const Task& task, const SteeringPolicy& policy,
    absl::Span<const Scene> starts, const EvaluationOptions& options,
    ThreadPool* pool);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_EVALUATION_H_

#include "core/controller/evaluation.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_format.h"
#include "core/base/parallel_for.h"
#include "core/base/status_macros.h"
#include "core/controller/collision.h"
#include "core/world/dynamics.h"
#include "core/world/sensors.h"

namespace roboemu {
namespace {

// Rolls `starts` out together, one step of all of them at a time.
void RolloutChunk(const Task& task, const SensorModel& sensors,
                  const SteeringPolicy& policy, double straight_below,
                  absl::Span<const Scene> starts, Trajectory* out) {
  const int scenes = static_cast<int>(starts.size());
  const int vehicles = static_cast<int>(task.vehicles.size());
  const int n_sensors = sensors.num_sensors();
  MatrixXd inputs(NumControllerInputs(n_sensors), scenes * vehicles);
  VectorXd steer(scenes * vehicles);
  std::vector<double> readings(n_sensors);
  std::vector<Pose> obstacles;
  for (int s = 0; s < scenes; ++s) {
    out[s].poses.clear();
    out[s].poses.reserve(task.steps + 1);
    out[s].poses.push_back(starts[s]);
    out[s].collided = false;
  }
  for (int k = 0; k < task.steps; ++k) {
    for (int s = 0; s < scenes; ++s) {
      const Scene& now = out[s].poses.back();
      for (int i = 0; i < vehicles; ++i) {
        obstacles.clear();
        for (int j = 0; j < vehicles; ++j) {
          if (j != i) obstacles.push_back(now[j]);
        }
        sensors.ComputeReadings(now[i], obstacles, absl::MakeSpan(readings));
        FillControllerInputs(readings, now[i].theta,
                             task.vehicles[i].lane_heading,
                             inputs.col(s * vehicles + i));
      }
    }
    policy.Steer(inputs, steer);
    for (int s = 0; s < scenes; ++s) {
      Scene next = out[s].poses.back();
      for (int i = 0; i < vehicles; ++i) {
        const Control c = SteerToControl(
            steer(s * vehicles + i), straight_below, task.dynamics.max_steer);
        next[i] = StepPose(next[i], ComputeMovement(task.dynamics, c));
      }
      for (int i = 0; i < vehicles; ++i) {
        if (VehicleCollides(task.vehicle, task.environment, next, i)) {
          out[s].collided = true;
        }
      }
      out[s].poses.push_back(std::move(next));
    }
  }
}

}  // namespace

absl::StatusOr<std::vector<Trajectory>> RolloutOnModel(
    const Task& task, const SteeringPolicy& policy,
    absl::Span<const Scene> starts, const EvaluationOptions& options,
    ThreadPool* pool) {
  RETURN_IF_ERROR(ValidateTask(task));
  if (starts.empty()) {
    return absl::InvalidArgumentError("evaluation.scenes: must not be empty");
  }
  if (options.chunk_scenes < 1) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "evaluation.chunk_scenes: must be >= 1, got %d", options.chunk_scenes));
  }
  for (size_t s = 0; s < starts.size(); ++s) {
    if (starts[s].size() != task.vehicles.size()) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "evaluation.scenes[%d]: must hold %d vehicles, got %d", s,
          task.vehicles.size(), starts[s].size()));
    }
  }
  ASSIGN_OR_RETURN(const SensorModel sensors,
                   SensorModel::Create(task.vehicle, task.environment));
  const int total = static_cast<int>(starts.size());
  const int chunks = (total + options.chunk_scenes - 1) / options.chunk_scenes;
  std::vector<Trajectory> trajectories(total);
  ParallelFor(
      pool, chunks,
      [&](int chunk) {
        const int begin = chunk * options.chunk_scenes;
        const int end = std::min(total, begin + options.chunk_scenes);
        RolloutChunk(task, sensors, policy, options.straight_below,
                     starts.subspan(begin, end - begin),
                     trajectories.data() + begin);
      },
      options.max_threads);
  return trajectories;
}

absl::StatusOr<EvaluationResult> EvaluatePolicy(
    const Task& task, const SteeringPolicy& policy,
    absl::Span<const Scene> starts, const EvaluationOptions& options,
    ThreadPool* pool) {
  ASSIGN_OR_RETURN(const std::vector<Trajectory> trajectories,
                   RolloutOnModel(task, policy, starts, options, pool));
  EvaluationResult result;
  result.scenes = static_cast<int>(trajectories.size());
  double successes = 0, collisions = 0, error = 0;
  for (const Trajectory& t : trajectories) {
    const TaskOutcome o = ScoreTrajectory(task, t);
    successes += o.success ? 1 : 0;
    collisions += o.collided ? 1 : 0;
    error += o.error;
    result.outcomes.push_back(o);
  }
  result.success_rate = successes / result.scenes;
  result.collision_rate = collisions / result.scenes;
  result.mean_error = error / result.scenes;
  return result;
}

int FirstCollisionStep(const Task& task, const Trajectory& trajectory) {
  for (size_t k = 1; k < trajectory.poses.size(); ++k) {
    const Scene& scene = trajectory.poses[k];
    for (size_t i = 0; i < scene.size(); ++i) {
      if (VehicleCollides(task.vehicle, task.environment, scene,
                          static_cast<int>(i))) {
        return static_cast<int>(k);
      }
    }
  }
  return -1;
}

}  // namespace roboemu

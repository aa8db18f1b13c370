// The controller tasks of docs/model.md §10 as data: environment, vehicles
// with their lanes, the start-scene sampler, the number of steps K, the
// success rule and the task error.
#ifndef ROBOEMU_CORE_CONTROLLER_TASK_H_
#define ROBOEMU_CORE_CONTROLLER_TASK_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/base/geometry.h"
#include "core/base/random.h"
#include "core/emulator/emulator_spec.h"
#include "core/world/dynamics.h"
#include "core/world/environment.h"
#include "core/world/vehicle.h"

namespace roboemu {

// The poses of a scene's vehicles, in the task's vehicle order.
using Scene = std::vector<Pose>;

// One vehicle of a task: where it starts and the lane it drives along.
struct TaskVehicle {
  // The start pose is drawn uniformly: x, y, and theta = wrap(lane_heading
  // + heading_offset).
  Range x;
  Range y;
  Range heading_offset;
  // The lane's direction (radians); the controller sees wrap(lane_heading
  // - theta) as (lane_cos, lane_sin).
  double lane_heading = 0.0;
};

enum class TaskKind {
  // Hold a distance from the wall, parallel to it.
  kFollowWall,
  // Every vehicle makes progress along its lane without a collision.
  kPass,
};

// A task, ready to roll out. Build it with MakeFollowWallTask or
// MakePassTask (or NamedTask), which hold the document's defaults;
// ValidateTask checks a hand-made one.
struct Task {
  std::string name;
  TaskKind kind = TaskKind::kFollowWall;
  VehicleGeometry vehicle;
  DynamicsOptions dynamics;
  double wall_thickness = 0.0;
  Environment environment;
  std::vector<TaskVehicle> vehicles;
  // Control steps K of a rollout.
  int steps = 0;
  // follow_wall: over the last final_steps poses, |y - target_y| <=
  // y_tolerance and |wrap(theta - lane_heading)| <= heading_tolerance.
  double target_y = 0.0;
  int final_steps = 0;
  double y_tolerance = 0.0;
  double heading_tolerance = 0.0;
  // pass: every vehicle moves at least min_progress along its lane.
  double min_progress = 0.0;
};

// follow_wall of docs/model.md §10; every default is the document's.
struct FollowWallOptions {
  VehicleGeometry vehicle;
  DynamicsOptions dynamics;
  double wall_thickness = 0.5;  // WT
  // Start: x, y - WT, heading offset from the lane (heading 0).
  Range start_x{0.0, 0.0};
  Range start_y_above_wall{1.5, 3.0};
  Range start_heading{-0.4, 0.4};
  int steps = 100;
  // target_y = WT + target_above_wall: the right side 1.0 from the wall.
  double target_above_wall = 1.5;
  int final_steps = 20;
  double y_tolerance = 0.3;
  double heading_tolerance = 0.1;
};

// pass of docs/model.md §10: A drives along +x, B towards it along -x.
struct PassOptions {
  VehicleGeometry vehicle;
  DynamicsOptions dynamics;
  double wall_thickness = 0.5;
  Range a_x{0.0, 0.0};
  Range b_x{18.0, 22.0};
  // Both vehicles: y - WT.
  Range start_y_above_wall{1.5, 3.0};
  // Heading offsets from each lane (A: 0, B: pi).
  Range start_heading{-0.2, 0.2};
  int steps = 120;
  double min_progress = 24.0;
};

// Return the task, or InvalidArgument naming the field (ValidateTask).
absl::StatusOr<Task> MakeFollowWallTask(const FollowWallOptions& options);
absl::StatusOr<Task> MakePassTask(const PassOptions& options);
// "follow_wall" or "pass" with the document's defaults; InvalidArgument
// otherwise.
absl::StatusOr<Task> NamedTask(absl::string_view name);

// Returns OK or InvalidArgument naming the field, e.g.
// "task.steps: must be >= 1, got 0" or
// "task.vehicles[1].x: lo must be <= hi, got [3, 2]".
absl::Status ValidateTask(const Task& task);

// Returns a start scene drawn from `rng`: for each vehicle in order, x, y,
// then the heading offset.
Scene SampleStartScene(const Task& task, Rng& rng);
// Returns `count` start scenes drawn from Rng(seed).
std::vector<Scene> SampleStartScenes(const Task& task, int count,
                                     uint64_t seed);

// A closed-loop rollout: poses[k] is the scene after k updates (k = 0 ...
// K), `collided` whether any vehicle collided after some update.
struct Trajectory {
  std::vector<Scene> poses;
  bool collided = false;
};

// A rollout scored by the task's rule.
struct TaskOutcome {
  bool success = false;
  bool collided = false;
  // follow_wall: mean |y - target_y| over the last final_steps poses;
  // pass: the mean progress of the vehicles along their lanes.
  double error = 0.0;
};

// Scores a trajectory of K + 1 scenes (trajectory.poses.size() must be
// task.steps + 1 and each scene must hold every vehicle).
TaskOutcome ScoreTrajectory(const Task& task, const Trajectory& trajectory);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_TASK_H_

#include "core/controller/task.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"
#include "core/controller/option_checks.h"

namespace roboemu {
namespace {

absl::Status CheckRange(const std::string& field, const Range& r) {
  if (!(std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo <= r.hi)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: lo must be <= hi (both finite), got [%g, %g]", field, r.lo, r.hi));
  }
  return absl::OkStatus();
}

Range Above(double wall_thickness, const Range& r) {
  return {wall_thickness + r.lo, wall_thickness + r.hi};
}

// What both tasks share: the straight wall, the vehicle and its dynamics.
Task BaseTask(const char* name, TaskKind kind, const VehicleGeometry& vehicle,
              const DynamicsOptions& dynamics, double wall_thickness,
              int steps) {
  Task task;
  task.name = name;
  task.kind = kind;
  task.vehicle = vehicle;
  task.dynamics = dynamics;
  task.wall_thickness = wall_thickness;
  task.environment = StraightWall(wall_thickness);
  task.steps = steps;
  return task;
}

}  // namespace

absl::StatusOr<Task> MakeFollowWallTask(const FollowWallOptions& o) {
  Task task = BaseTask("follow_wall", TaskKind::kFollowWall, o.vehicle,
                       o.dynamics, o.wall_thickness, o.steps);
  task.vehicles.push_back({o.start_x,
                           Above(o.wall_thickness, o.start_y_above_wall),
                           o.start_heading, 0.0});
  task.target_y = o.wall_thickness + o.target_above_wall;
  task.final_steps = o.final_steps;
  task.y_tolerance = o.y_tolerance;
  task.heading_tolerance = o.heading_tolerance;
  RETURN_IF_ERROR(ValidateTask(task));
  return task;
}

absl::StatusOr<Task> MakePassTask(const PassOptions& o) {
  Task task = BaseTask("pass", TaskKind::kPass, o.vehicle, o.dynamics,
                       o.wall_thickness, o.steps);
  const Range y = Above(o.wall_thickness, o.start_y_above_wall);
  task.vehicles.push_back({o.a_x, y, o.start_heading, 0.0});
  task.vehicles.push_back({o.b_x, y, o.start_heading, kPi});
  task.min_progress = o.min_progress;
  RETURN_IF_ERROR(ValidateTask(task));
  return task;
}

absl::StatusOr<Task> NamedTask(absl::string_view name) {
  if (name == "follow_wall") return MakeFollowWallTask({});
  if (name == "pass") return MakePassTask({});
  return absl::InvalidArgumentError(absl::StrCat(
      "task.name: must be follow_wall or pass, got \"", name, "\""));
}

absl::Status ValidateTask(const Task& task) {
  RETURN_IF_ERROR(ValidateVehicleGeometry(task.vehicle));
  RETURN_IF_ERROR(ValidateDynamicsOptions(task.dynamics));
  RETURN_IF_ERROR(ValidateEnvironment(task.environment));
  if (task.dynamics.vehicle_width != task.vehicle.width) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "task.dynamics.vehicle_width: must equal vehicle.width %g, got %g",
        task.vehicle.width, task.dynamics.vehicle_width));
  }
  if (task.vehicles.empty()) {
    return absl::InvalidArgumentError("task.vehicles: must not be empty");
  }
  for (size_t i = 0; i < task.vehicles.size(); ++i) {
    const TaskVehicle& v = task.vehicles[i];
    const std::string field = absl::StrCat("task.vehicles[", i, "]");
    RETURN_IF_ERROR(CheckRange(field + ".x", v.x));
    RETURN_IF_ERROR(CheckRange(field + ".y", v.y));
    RETURN_IF_ERROR(CheckRange(field + ".heading_offset", v.heading_offset));
    if (!std::isfinite(v.lane_heading)) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".lane_heading: must be finite"));
    }
  }
  if (task.steps < 1) {
    return absl::InvalidArgumentError(
        absl::StrFormat("task.steps: must be >= 1, got %d", task.steps));
  }
  if (task.kind == TaskKind::kFollowWall) {
    if (task.final_steps < 1 || task.final_steps > task.steps) {
      return absl::InvalidArgumentError(
          absl::StrFormat("task.final_steps: must be in [1, %d], got %d",
                          task.steps, task.final_steps));
    }
    if (!std::isfinite(task.target_y)) {
      return absl::InvalidArgumentError("task.target_y: must be finite");
    }
    RETURN_IF_ERROR(CheckFields("task",
                                {{"y_tolerance", task.y_tolerance},
                                 {"heading_tolerance", task.heading_tolerance}},
                                /*positive=*/false));
  } else {
    RETURN_IF_ERROR(CheckFields("task", {{"min_progress", task.min_progress}},
                                /*positive=*/false));
  }
  return absl::OkStatus();
}

Scene SampleStartScene(const Task& task, Rng& rng) {
  Scene scene;
  scene.reserve(task.vehicles.size());
  for (const TaskVehicle& v : task.vehicles) {
    Pose pose;
    pose.x = Uniform(rng, v.x.lo, v.x.hi);
    pose.y = Uniform(rng, v.y.lo, v.y.hi);
    pose.theta = WrapAngle(v.lane_heading + Uniform(rng, v.heading_offset.lo,
                                                    v.heading_offset.hi));
    scene.push_back(pose);
  }
  return scene;
}

std::vector<Scene> SampleStartScenes(const Task& task, int count,
                                     uint64_t seed) {
  Rng rng(seed);
  std::vector<Scene> scenes;
  scenes.reserve(count);
  for (int i = 0; i < count; ++i) scenes.push_back(SampleStartScene(task, rng));
  return scenes;
}

TaskOutcome ScoreTrajectory(const Task& task, const Trajectory& trajectory) {
  TaskOutcome outcome;
  outcome.collided = trajectory.collided;
  const Scene& first = trajectory.poses.front();
  const Scene& last = trajectory.poses.back();
  bool ok = !trajectory.collided;
  if (task.kind == TaskKind::kFollowWall) {
    const int end = static_cast<int>(trajectory.poses.size()) - 1;
    double sum = 0.0;
    int count = 0;
    for (int k = end - task.final_steps + 1; k <= end; ++k) {
      for (size_t i = 0; i < task.vehicles.size(); ++i) {
        const Pose& p = trajectory.poses[k][i];
        const double dy = std::abs(p.y - task.target_y);
        const double dh =
            std::abs(WrapAngle(p.theta - task.vehicles[i].lane_heading));
        ok = ok && dy <= task.y_tolerance && dh <= task.heading_tolerance;
        sum += dy;
        ++count;
      }
    }
    outcome.error = sum / count;
  } else {
    double sum = 0.0;
    for (size_t i = 0; i < task.vehicles.size(); ++i) {
      const double h = task.vehicles[i].lane_heading;
      const double progress = (last[i].x - first[i].x) * std::cos(h) +
                              (last[i].y - first[i].y) * std::sin(h);
      ok = ok && progress >= task.min_progress;
      sum += progress;
    }
    outcome.error = sum / task.vehicles.size();
  }
  outcome.success = ok;
  return outcome;
}

}  // namespace roboemu

#include "server/controller_queries.h"

#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "api/field_checks.h"
#include "api/query_conversions.h"
#include "api/world_conversions.h"
#include "core/base/status_macros.h"
#include "core/controller/evaluation.h"
#include "core/controller/task.h"

namespace roboemu::server {
absl::Status QueryController(const ControllerModel& model,
                             const v1::QueryRequest& request, int64_t row_count,
                             v1::QueryResponse* response) {
  const Controller& controller = model.controller();
  const bool nested = request.inputs_size() > 0;
  MatrixXd rows;
  if (nested) {
    ASSIGN_OR_RETURN(
        rows, api::MatrixFromRows(request.inputs(), controller.num_inputs(),
                                  "inputs"));
  } else {
    ASSIGN_OR_RETURN(rows,
                     api::MatrixFromPacked(request.packed(), row_count,
                                           controller.num_inputs(), "packed"));
  }
  // The controller reads one column per vehicle.
  const MatrixXd inputs = rows.transpose();
  const Eigen::Index count = inputs.cols();
  VectorXd steer(count);
  if (!request.want_jacobian()) {
    controller.Steer(inputs, steer);
  } else {
    Controller::Tape tape;
    controller.Forward(inputs, &tape, steer);
    VectorXd d_weights = VectorXd::Zero(controller.num_parameters());
    MatrixXd d_inputs;
    // Each column's steer depends on that column alone, so one backward
    // pass with unit seeds gives every row's gradient.
    controller.Backward(tape, VectorXd::Ones(count), d_weights, &d_inputs);
    // A row's Jacobian is 1 x inputs: the row of d_inputs^T.
    if (nested) {
      api::MatrixToRows(d_inputs.transpose(), response->mutable_jacobians());
    } else {
      api::MatrixToPacked(d_inputs.transpose(), 0, count,
                          response->mutable_packed_jacobians());
    }
  }
  if (nested) {
    api::MatrixToRows(steer, response->mutable_outputs());
  } else {
    api::MatrixToPacked(steer, 0, count, response->mutable_packed_outputs());
  }
  return absl::OkStatus();
}

absl::Status RolloutController(ModelRegistry& models,
                               const v1::RolloutRequest& request,
                               v1::RolloutResponse* response) {
  absl::StatusOr<std::shared_ptr<const ControllerModel>> model =
      models.GetController(request.controller_model_id());
  if (!model.ok()) {
    return absl::Status(
        model.status().code(),
        absl::StrCat("controller_model_id: ", model.status().message()));
  }
  const std::string name =
      request.task().empty() ? (*model)->task() : request.task();
  absl::StatusOr<Task> task = NamedTask(name);
  if (!task.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("task: must be follow_wall or pass, got \"", name, "\""));
  }
  if (request.task_steps() < 0 || request.task_steps() > 100000) {
    return absl::InvalidArgumentError(absl::StrCat(
        "task_steps: must be in [0, 100000], got ", request.task_steps()));
  }
  if (request.task_steps() > 0) task->steps = request.task_steps();
  RETURN_IF_ERROR(api::RenameField(ValidateTask(*task), "task", "task_steps"));
  const int scenes = request.scenes() == 0 ? 1 : request.scenes();
  if (scenes < 1 || scenes > kMaxRolloutScenes) {
    return absl::InvalidArgumentError(absl::StrCat(
        "scenes: must be in [1, ", kMaxRolloutScenes, "], got ", scenes));
  }
  const Controller& controller = (*model)->controller();
  if (controller.options().num_sensors != NumSensors(task->vehicle)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "controller_model_id: the controller reads ",
        controller.options().num_sensors, " sensors, the task's vehicle ",
        NumSensors(task->vehicle)));
  }
  const std::vector<Scene> starts = SampleStartScenes(
      *task, scenes, request.seed() == 0 ? 1 : request.seed());
  ASSIGN_OR_RETURN(
      const std::vector<Trajectory> trajectories,
      RolloutOnModel(*task, controller, starts, EvaluationOptions(), nullptr));
  int successes = 0, collisions = 0;
  for (const Trajectory& trajectory : trajectories) {
    const TaskOutcome outcome = ScoreTrajectory(*task, trajectory);
    v1::ControllerTrajectory* out = response->add_trajectories();
    for (size_t i = 0; i < task->vehicles.size(); ++i) {
      v1::VehiclePath* path = out->add_vehicles();
      for (const Scene& scene : trajectory.poses) {
        api::PoseToProto(scene[i], path->add_poses());
      }
    }
    out->set_collided(outcome.collided);
    out->set_first_collision_step(FirstCollisionStep(*task, trajectory));
    out->set_success(outcome.success);
    out->set_error(outcome.error);
    successes += outcome.success;
    collisions += outcome.collided;
  }
  response->set_success_rate(static_cast<double>(successes) / scenes);
  response->set_collision_rate(static_cast<double>(collisions) / scenes);
  response->set_task(task->name);
  api::EnvironmentToProto(task->environment, task->wall_thickness,
                          response->mutable_environment());
  return absl::OkStatus();
}

}  // namespace roboemu::server

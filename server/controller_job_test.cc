// Controller jobs through the in-process server: StartJob, the curve with
// the validation rates, the published controller model answering Query,
// Simulator.Rollout of it, and every invalid controller job rejected with
// INVALID_ARGUMENT naming its field.
#include <grpcpp/client_context.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/controller/task.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/grpc_matchers.h"
#include "tests/testing/rpc_requests.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/test_server.h"
#include "tests/testing/trainer_calls.h"

namespace roboemu::testing {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::SizeIs;
using ::testing::StartsWith;

class ControllerJobTest : public ::testing::Test {
 protected:
  absl::StatusOr<v1::StartJobResponse> Start(
      const v1::StartJobRequest& request) {
    return CallRpc(*trainer_, &v1::Trainer::Stub::StartJob, request);
  }
  // StartJob's error message for `request`, which must be INVALID_ARGUMENT.
  std::string Rejection(const v1::StartJobRequest& request) {
    absl::StatusOr<v1::StartJobResponse> response = Start(request);
    EXPECT_EQ(response.status().code(), absl::StatusCode::kInvalidArgument)
        << response.status();
    return std::string(response.status().message());
  }
  absl::StatusOr<v1::QueryResponse> Query(const v1::QueryRequest& request) {
    return CallRpc(*emulators_, &v1::Emulators::Stub::Query, request);
  }
  absl::StatusOr<v1::RolloutResponse> Rollout(
      const v1::RolloutRequest& request) {
    return CallRpc(*simulator_, &v1::Simulator::Stub::Rollout, request);
  }

  TestServer server_;
  std::unique_ptr<v1::Trainer::Stub> trainer_ = server_.trainer();
  std::unique_ptr<v1::Emulators::Stub> emulators_ = server_.emulators();
  std::unique_ptr<v1::Simulator::Stub> simulator_ = server_.simulator();
};

// A query row of controller inputs: readings r0..r33 and the lane's
// direction at heading offset `phi`.
v1::Row InputRow(double reading, double phi) {
  v1::Row row;
  for (int i = 0; i < 34; ++i) row.add_values(reading + 0.01 * i);
  row.add_values(std::cos(phi));
  row.add_values(std::sin(phi));
  return row;
}

TEST_F(ControllerJobTest, TrainsThroughTheAnalyticalModelToAControllerModel) {
  const std::string id = StartJob(trainer_.get(), SmallControllerJob(5));
  v1::Job final_job;
  const std::vector<v1::CurvePoint> points =
      Watch(trainer_.get(), id, 0, &final_job);
  ASSERT_THAT(points, SizeIs(5));
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(points[i].cycle(), i + 1);
    EXPECT_GT(points[i].cost(), 0.0);
    EXPECT_GE(points[i].success_rate(), 0.0);
    EXPECT_LE(points[i].success_rate(), 1.0);
    // 4 validation scenes: rates are multiples of a quarter.
    EXPECT_EQ(points[i].collision_rate() * 4,
              std::round(points[i].collision_rate() * 4));
    EXPECT_GT(points[i].learning_rate_hidden(), 0.0);
  }
  ASSERT_EQ(final_job.state(), v1::JOB_STATE_SUCCEEDED) << final_job.error();
  EXPECT_EQ(final_job.cycles(), 5);
  EXPECT_EQ(final_job.request().controller().task(), "follow_wall");
  ASSERT_FALSE(final_job.model_id().empty());

  ROBOEMU_ASSERT_OK_AND_ASSIGN(
      const v1::Model model,
      CallRpc(*emulators_, &v1::Emulators::Stub::GetModel,
              WithModelId<v1::GetModelRequest>(final_job.model_id())));
  EXPECT_EQ(model.kind(), v1::EMULATOR_KIND_CONTROLLER);
  EXPECT_EQ(model.num_inputs(), 36);
  EXPECT_EQ(model.num_outputs(), 1);
  EXPECT_EQ(model.hidden_units(), 4);
  ASSERT_THAT(model.input_names(), SizeIs(36));
  EXPECT_EQ(model.input_names(0), "r0");
  EXPECT_EQ(model.input_names(33), "r33");
  EXPECT_EQ(model.input_names(34), "lane_cos");
  EXPECT_EQ(model.input_names(35), "lane_sin");
  EXPECT_THAT(model.output_names(), ElementsAre("steer"));
  EXPECT_EQ(model.job_id(), id);
}

TEST_F(ControllerJobTest, QueryAnswersSteerAndItsGradient) {
  const std::string model_id =
      TrainModel(trainer_.get(), SmallControllerJob(3));
  v1::QueryRequest request;
  request.set_model_id(model_id);
  *request.add_inputs() = InputRow(1.0, 0.2);
  *request.add_inputs() = InputRow(2.5, -0.3);
  request.set_want_jacobian(true);
  ROBOEMU_ASSERT_OK_AND_ASSIGN(const v1::QueryResponse response,
                               Query(request));
  ASSERT_THAT(response.outputs(), SizeIs(2));
  ASSERT_THAT(response.jacobians(), SizeIs(2));
  const double max_steer = DynamicsOptions().max_steer;
  for (int r = 0; r < 2; ++r) {
    ASSERT_THAT(response.outputs(r).values(), SizeIs(1));
    EXPECT_LE(std::abs(response.outputs(r).values(0)), max_steer);
    ASSERT_THAT(response.jacobians(r).values(), SizeIs(36));
  }
  // Each row's gradient against central differences of the steer.
  const double h = 1e-5;
  for (int column : {0, 17, 34, 35}) {
    v1::QueryRequest shifted;
    shifted.set_model_id(model_id);
    for (double sign : {1.0, -1.0}) {
      v1::Row row = InputRow(2.5, -0.3);
      row.set_values(column, row.values(column) + sign * h);
      *shifted.add_inputs() = row;
    }
    ROBOEMU_ASSERT_OK_AND_ASSIGN(const v1::QueryResponse fd, Query(shifted));
    const double slope =
        (fd.outputs(0).values(0) - fd.outputs(1).values(0)) / (2 * h);
    EXPECT_NEAR(response.jacobians(1).values(column), slope, 1e-7) << column;
  }
  // A row of the wrong width names it.
  v1::QueryRequest narrow;
  narrow.set_model_id(model_id);
  narrow.add_inputs()->add_values(1.0);
  EXPECT_THAT(Query(narrow), StatusIs(absl::StatusCode::kInvalidArgument,
                                      StartsWith("inputs[0]")));
}

TEST_F(ControllerJobTest, RolloutReturnsTheClosedLoopTrajectories) {
  const std::string model_id =
      TrainModel(trainer_.get(), SmallControllerJob(2));
  v1::RolloutRequest request;
  request.set_controller_model_id(model_id);
  request.set_scenes(3);
  request.set_seed(5);
  ROBOEMU_ASSERT_OK_AND_ASSIGN(const v1::RolloutResponse response,
                               Rollout(request));
  EXPECT_EQ(response.task(), "follow_wall");
  const Task task = *NamedTask("follow_wall");
  const std::vector<Scene> starts = SampleStartScenes(task, 3, 5);
  ASSERT_THAT(response.trajectories(), SizeIs(3));
  int successes = 0, collisions = 0;
  for (int s = 0; s < 3; ++s) {
    const v1::ControllerTrajectory& t = response.trajectories(s);
    ASSERT_THAT(t.vehicles(), SizeIs(1));
    ASSERT_THAT(t.vehicles(0).poses(), SizeIs(task.steps + 1));
    EXPECT_EQ(t.vehicles(0).poses(0).x(), starts[s][0].x);
    EXPECT_EQ(t.vehicles(0).poses(0).y(), starts[s][0].y);
    EXPECT_EQ(t.vehicles(0).poses(0).theta(), starts[s][0].theta);
    // The vehicle moves at about dist_per_interval a step.
    const v1::Pose& last = t.vehicles(0).poses(task.steps);
    EXPECT_GT(std::hypot(last.x() - starts[s][0].x, last.y() - starts[s][0].y),
              0.5 * task.steps * task.dynamics.dist_per_interval);
    EXPECT_EQ(t.collided(), t.first_collision_step() >= 1);
    successes += t.success();
    collisions += t.collided();
  }
  EXPECT_EQ(response.success_rate(), successes / 3.0);
  EXPECT_EQ(response.collision_rate(), collisions / 3.0);

  // pass has two vehicles; the controller reads the same inputs.
  request.set_task("pass");
  request.set_task_steps(12);
  ROBOEMU_ASSERT_OK_AND_ASSIGN(const v1::RolloutResponse pass,
                               Rollout(request));
  ASSERT_THAT(pass.trajectories(), SizeIs(3));
  ASSERT_THAT(pass.trajectories(0).vehicles(), SizeIs(2));
  EXPECT_THAT(pass.trajectories(0).vehicles(1).poses(), SizeIs(13));

  request.set_task("circle");
  EXPECT_THAT(Rollout(request),
              StatusIs(absl::StatusCode::kInvalidArgument, StartsWith("task")));
  request.set_task("");
  request.set_task_steps(0);
  request.set_scenes(-1);
  EXPECT_THAT(Rollout(request), StatusIs(absl::StatusCode::kInvalidArgument,
                                         StartsWith("scenes")));
  request.set_scenes(1);
  request.set_controller_model_id("model-nope");
  EXPECT_THAT(Rollout(request), StatusIs(absl::StatusCode::kNotFound,
                                         StartsWith("controller_model_id")));
}

TEST_F(ControllerJobTest, TrainsThroughEmulatorsAndChecksTheirKindAndShape) {
  const std::string sensors = TrainModel(trainer_.get(), SmallJob(3));
  const std::string dynamics = TrainModel(trainer_.get(), SmallDynamicsJob(3));
  const std::string id = StartJob(
      trainer_.get(), SmallControllerJob(2, sensors, dynamics, "follow_wall"));
  const v1::Job done = WaitUntil(trainer_.get(), id, [](const v1::Job& job) {
    return job.state() != v1::JOB_STATE_QUEUED &&
           job.state() != v1::JOB_STATE_RUNNING;
  });
  EXPECT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED) << done.error();
  // Mixed: the emulator's readings, the analytical movements.
  EXPECT_THAT(Start(SmallControllerJob(1, sensors, "analytical")), IsOk());

  EXPECT_THAT(Rejection(SmallControllerJob(1, dynamics, dynamics)),
              StartsWith("controller.sensors: must be a sensors emulator"));
  EXPECT_THAT(Rejection(SmallControllerJob(1, sensors, sensors)),
              StartsWith("controller.dynamics: must be a dynamics emulator"));
  EXPECT_THAT(Rejection(SmallControllerJob(1, "model-nope", dynamics)),
              StartsWith("controller.sensors: no model \"model-nope\""));
  EXPECT_THAT(Rejection(SmallControllerJob(1, sensors, "model-nope")),
              StartsWith("controller.dynamics: no model"));
  // en1 reads no obstructing vehicle; pass needs one.
  EXPECT_THAT(Rejection(SmallControllerJob(1, sensors, dynamics, "pass")),
              StartsWith("controller.sensors: must have 1 obstructing"));
  // A controller is no sensor model.
  EXPECT_THAT(Rejection(SmallControllerJob(1, done.model_id(), dynamics)),
              StartsWith("controller.sensors: model"));
  // An emulator answers no controller rollout.
  v1::RolloutRequest rollout;
  rollout.set_controller_model_id(sensors);
  EXPECT_THAT(Rollout(rollout),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("is an emulator, not a controller")));
}

TEST_F(ControllerJobTest, InvalidControllerJobsNameTheirField) {
  auto with = [](auto change) {
    v1::StartJobRequest request = SmallControllerJob(2);
    change(request.mutable_controller());
    return request;
  };
  using Job = v1::ControllerJob;
  EXPECT_THAT(Rejection(with([](Job* j) { j->set_task("circle"); })),
              StartsWith("controller.task: must be follow_wall or pass"));
  EXPECT_THAT(
      Rejection(
          with([](Job* j) { j->mutable_stages(0)->set_rollout_steps(0); })),
      StartsWith("controller.stages[0].rollout_steps: must be in [1, 1000]"));
  EXPECT_THAT(Rejection(with(
                  [](Job* j) { j->mutable_stages(0)->set_rollout_steps(-3); })),
              StartsWith("controller.stages[0].rollout_steps"));
  EXPECT_THAT(Rejection(with([](Job* j) {
                j->mutable_stages(0)->set_rollout_steps(1001);
              })),
              HasSubstr("got 1001"));
  EXPECT_THAT(Rejection(with([](Job* j) { j->set_task_steps(5000); })),
              StartsWith("controller.task_steps: must be in [1, 1000]"));
  EXPECT_THAT(Rejection(with([](Job* j) { j->set_task_steps(-1); })),
              StartsWith("controller.task_steps"));
  EXPECT_THAT(Rejection(with([](Job* j) { j->set_task_steps(10); })),
              StartsWith("controller.task_steps: must be >= the task's "
                         "final_steps (20)"));
  EXPECT_THAT(
      Rejection(with([](Job* j) { j->mutable_stages(0)->set_adam_steps(0); })),
      StartsWith("controller.stages[0].adam_steps"));
  EXPECT_THAT(Rejection(with([](Job* j) { j->set_scenes_per_batch(5000); })),
              StartsWith("controller.scenes_per_batch: must be in [1, 4096]"));
  EXPECT_THAT(Rejection(with([](Job* j) { j->set_hidden_units(2000); })),
              StartsWith("controller.hidden_units"));
  EXPECT_THAT(Rejection(with([](Job* j) { j->set_hidden_layers(5); })),
              StartsWith("controller.hidden_layers"));
  EXPECT_THAT(Rejection(with([](Job* j) { j->set_truncation(-1); })),
              StartsWith("controller.truncation"));
  EXPECT_THAT(
      Rejection(with([](Job* j) { j->set_algorithm(v1::ALGORITHM_RPROP); })),
      StartsWith("controller.algorithm: only ALGORITHM_ADAM"));
  EXPECT_THAT(Rejection(with([](Job* j) { j->set_learning_rate(-1); })),
              StartsWith("controller.learning_rate"));
  EXPECT_THAT(Rejection(with([](Job* j) { j->set_sensors(""); })),
              StartsWith("controller.sensors: a model id or \"analytical\""));
  EXPECT_THAT(Rejection(with([](Job* j) { j->set_dynamics(""); })),
              StartsWith("controller.dynamics"));
  EXPECT_THAT(Rejection(with([](Job* j) { j->set_max_seconds(NAN); })),
              HasSubstr("controller.max_seconds"));
  v1::StartJobRequest with_preset = SmallControllerJob(2);
  with_preset.set_preset("en1v4");
  EXPECT_THAT(Rejection(with_preset),
              StartsWith("controller: a controller job takes no preset"));
  // Too many curve points for the server's limit names report_every.
  v1::StartJobRequest long_job = SmallControllerJob(2);
  long_job.mutable_controller()->mutable_stages(0)->set_adam_steps(1000000);
  long_job.mutable_controller()->add_stages()->CopyFrom(
      long_job.controller().stages(0));
  EXPECT_THAT(Rejection(long_job), StartsWith("options.report_every"));
}

}  // namespace
}  // namespace roboemu::testing

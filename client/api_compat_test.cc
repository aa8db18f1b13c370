#include "client/api_compat.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu::api {
namespace {

using ::testing::HasSubstr;

TEST(ApiCompatTest, JobStateNamesRoundTrip) {
  const v1::JobState states[] = {
      v1::JOB_STATE_QUEUED,  v1::JOB_STATE_RUNNING, v1::JOB_STATE_SUCCEEDED,
      v1::JOB_STATE_STOPPED, v1::JOB_STATE_FAILED,  v1::JOB_STATE_INTERRUPTED};
  const char* names[] = {"queued",  "running", "succeeded",
                         "stopped", "failed",  "interrupted"};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(JobStateName(states[i]), names[i]);
    absl::StatusOr<v1::JobState> back = JobStateFromName(names[i]);
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(*back, states[i]);
  }
  EXPECT_EQ(JobStateName(v1::JOB_STATE_UNSPECIFIED), "unspecified");
  absl::StatusOr<v1::JobState> bad = JobStateFromName("done");
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(bad.status().message(), HasSubstr("\"done\""));
}

TEST(ApiCompatTest, StopReasonAndKindNames) {
  EXPECT_EQ(StopReasonName(v1::STOP_REASON_MAX_CYCLES), "max_cycles");
  EXPECT_EQ(StopReasonName(v1::STOP_REASON_TARGET_REACHED), "target_reached");
  EXPECT_EQ(StopReasonName(v1::STOP_REASON_TIME_LIMIT), "time_limit");
  EXPECT_EQ(StopReasonName(v1::STOP_REASON_STOP_REQUESTED), "stop_requested");
  EXPECT_EQ(StopReasonName(v1::STOP_REASON_UNSPECIFIED), "-");
  EXPECT_EQ(EmulatorKindName(v1::EMULATOR_KIND_SENSORS), "sensors");
  EXPECT_EQ(EmulatorKindName(v1::EMULATOR_KIND_DYNAMICS), "dynamics");
}

TEST(ApiCompatTest, TerminalStates) {
  EXPECT_FALSE(IsTerminal(v1::JOB_STATE_QUEUED));
  EXPECT_FALSE(IsTerminal(v1::JOB_STATE_RUNNING));
  EXPECT_TRUE(IsTerminal(v1::JOB_STATE_SUCCEEDED));
  EXPECT_TRUE(IsTerminal(v1::JOB_STATE_STOPPED));
  EXPECT_TRUE(IsTerminal(v1::JOB_STATE_FAILED));
  EXPECT_TRUE(IsTerminal(v1::JOB_STATE_INTERRUPTED));
}

TEST(ApiCompatTest, FromGrpcStatusKeepsCodeAndMessage) {
  const absl::Status s =
      FromGrpcStatus(grpc::Status(grpc::StatusCode::NOT_FOUND, "no job x"));
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(s.message(), "no job x");
  EXPECT_TRUE(FromGrpcStatus(grpc::Status::OK).ok());
}

TEST(ApiCompatTest, VehicleFromProtoAppliesSetFieldsOnly) {
  VehicleGeometry base;
  base.width = 1.5;
  v1::VehicleGeometry proto;
  proto.set_sensor_range(4);
  proto.set_front_sensors(3);
  absl::StatusOr<VehicleGeometry> g = VehicleFromProto(proto, base, "spec");
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ(g->width, 1.5);
  EXPECT_EQ(g->sensor_range, 4);
  EXPECT_EQ(g->front_sensors, 3);
  EXPECT_EQ(g->right_sensors, 12);

  proto.set_width(-1);
  g = VehicleFromProto(proto, base, "spec.vehicle");
  EXPECT_EQ(g.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(g.status().message(), HasSubstr("spec.vehicle.width"));
}

TEST(ApiCompatTest, EnvironmentFromProtoNamedWallsAndOpen) {
  v1::Environment proto;
  absl::StatusOr<Environment> env = EnvironmentFromProto(proto, "env");
  ASSERT_TRUE(env.ok()) << env.status();
  EXPECT_EQ(env->name, "straight");
  ASSERT_EQ(env->walls.size(), 1u);
  EXPECT_EQ(env->walls[0].offset, 0.5);  // the default wall thickness

  proto.set_name("l_shape");
  proto.set_wall_thickness(0.25);
  env = EnvironmentFromProto(proto, "env");
  ASSERT_TRUE(env.ok()) << env.status();
  ASSERT_EQ(env->walls.size(), 2u);
  EXPECT_EQ(env->walls[1].offset, 0.25);

  proto.set_name("open");
  env = EnvironmentFromProto(proto, "env");
  ASSERT_TRUE(env.ok()) << env.status();
  EXPECT_TRUE(env->walls.empty());

  proto.Clear();
  v1::Wall* wall = proto.add_walls();
  wall->mutable_normal()->set_x(0.6);
  wall->mutable_normal()->set_y(0.8);
  wall->set_offset(2);
  env = EnvironmentFromProto(proto, "env");
  ASSERT_TRUE(env.ok()) << env.status();
  ASSERT_EQ(env->walls.size(), 1u);
  EXPECT_EQ(env->walls[0].normal.y, 0.8);

  wall->mutable_normal()->set_y(1);
  env = EnvironmentFromProto(proto, "spec.environment");
  EXPECT_EQ(env.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(env.status().message(),
              HasSubstr("spec.environment.walls[0].normal"));

  proto.Clear();
  proto.set_name("maze");
  env = EnvironmentFromProto(proto, "spec.environment");
  EXPECT_THAT(env.status().message(), HasSubstr("spec.environment.name"));
}

}  // namespace
}  // namespace roboemu::api

#include "api/world_conversions.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::api {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::testing::StartsWith;

TEST(ControlFromProtoTest, NamesTheControl) {
  v1::Control control;
  control.set_go(2);
  control.set_turn(1);
  EXPECT_THAT(ControlFromProto(control, DynamicsOptions(), "controls[3]"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("controls[3].go: must be 0 or 1, got 2")));
  control.set_go(1);
  control.set_angle(5.0);
  EXPECT_THAT(ControlFromProto(control, DynamicsOptions(), "controls[3]"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("controls[3].angle")));
}

TEST(EnvironmentFromProtoTest, DefaultsToTheStraightWall) {
  auto env = EnvironmentFromProto(v1::Environment(), "environment");
  ASSERT_THAT(env, IsOk());
  ASSERT_EQ(env->walls.size(), 1u);
  // docs/model.md §3: a = (0, 1), b = WT = 0.5.
  EXPECT_EQ(env->walls[0].normal.x, 0.0);
  EXPECT_EQ(env->walls[0].normal.y, 1.0);
  EXPECT_EQ(env->walls[0].offset, 0.5);
  v1::Environment open;
  open.set_name("open");
  EXPECT_TRUE(EnvironmentFromProto(open, "environment")->walls.empty());
}

TEST(VehicleRoundTripTest, ToProtoAndBackIsIdentity) {
  VehicleGeometry vehicle;
  vehicle.width = 1.25;
  vehicle.rear_sensors = 2;
  v1::VehicleGeometry proto;
  VehicleToProto(vehicle, &proto);
  auto back = VehicleFromProto(proto, VehicleGeometry(), "vehicle");
  ASSERT_THAT(back, IsOk());
  EXPECT_EQ(back->width, 1.25);
  EXPECT_EQ(back->rear_sensors, 2);
  EXPECT_EQ(back->dist_axle_front, vehicle.dist_axle_front);
}

TEST(EmulatorSpecRoundTripTest, ToProtoAndBackIsIdentity) {
  auto spec = StandardEmulatorSpec("en3");
  ASSERT_THAT(spec, IsOk());
  v1::EmulatorSpec proto;
  EmulatorSpecToProto(*spec, &proto);
  proto.set_base("en3");
  auto back = EmulatorSpecFromProto(proto, "spec");
  ASSERT_THAT(back, IsOk());
  EXPECT_EQ(back->num_obstacles, spec->num_obstacles);
  EXPECT_EQ(back->obstacle_y.hi, spec->obstacle_y.hi);
  EXPECT_EQ(back->environment.walls.size(), spec->environment.walls.size());
  EXPECT_EQ(back->wall_thickness, spec->wall_thickness);
}

}  // namespace
}  // namespace roboemu::api

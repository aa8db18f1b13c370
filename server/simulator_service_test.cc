// The Simulator service through the in-process server: the analytical
// sensors and dynamics of docs/model.md, and each field error.
#include "server/simulator_service.h"

#include <cmath>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/grpc_matchers.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/test_server.h"

namespace roboemu::testing {
namespace {

using ::testing::SizeIs;
using ::testing::StartsWith;
using Stub = v1::Simulator::Stub;

class SimulatorServiceTest : public ::testing::Test {
 protected:
  TestServer server_;
  std::unique_ptr<Stub> simulator_ = server_.simulator();
};

TEST_F(SimulatorServiceTest, DescribeVehicleFollowsTheModelLayout) {
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::DescribeVehicleResponse response,
                               CallRpc(*simulator_, &Stub::DescribeVehicle,
                                       v1::DescribeVehicleRequest()));
  ASSERT_THAT(response.sensors(), SizeIs(34));
  EXPECT_EQ(response.vehicle().width(), 1.0);
  // docs/model.md §2: sensor 0 at u = -2 + sep/2 with sep = 2.5/12, v = -W/2,
  // beam (0,-1).
  const v1::Sensor& s0 = response.sensors(0);
  EXPECT_EQ(s0.face(), v1::FACE_RIGHT);
  EXPECT_NEAR(s0.position().x(), -2.0 + 0.5 * 2.5 / 12.0, 1e-12);
  EXPECT_NEAR(s0.position().y(), -0.5, 1e-12);
  EXPECT_NEAR(s0.direction().y(), -1.0, 1e-12);
  // Sensor 24: first front sensor, at u = 0.5, v = -W/2 + W/10.
  const v1::Sensor& s24 = response.sensors(24);
  EXPECT_EQ(s24.face(), v1::FACE_FRONT);
  EXPECT_EQ(s24.index_on_face(), 0);
  EXPECT_NEAR(s24.position().x(), 0.5, 1e-12);
  EXPECT_NEAR(s24.position().y(), -0.4, 1e-12);
}

TEST_F(SimulatorServiceTest, DescribeVehicleWithANegativeWidthIsInvalid) {
  v1::DescribeVehicleRequest bad;
  bad.mutable_vehicle()->set_width(-1);
  EXPECT_THAT(CallRpc(*simulator_, &Stub::DescribeVehicle, bad),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("vehicle.width")));
}

v1::SimulateSensorsRequest OneScene() {
  v1::SimulateSensorsRequest request;
  v1::Scene* scene = request.add_scenes();
  scene->mutable_pose()->set_x(1.0);
  scene->mutable_pose()->set_y(2.0);
  return request;
}

TEST_F(SimulatorServiceTest, SimulateSensorsMatchesSeedEquation23) {
  ROBOEMU_ASSERT_OK_AND_ASSIGN(
      v1::SimulateSensorsResponse response,
      CallRpc(*simulator_, &Stub::SimulateSensors, OneScene()));
  ASSERT_THAT(response.readings(), SizeIs(1));
  ASSERT_THAT(response.readings(0).values(), SizeIs(34));
  // theta = 0: d = (y - WT) - W/2 = 2 - 0.5 - 0.5 = 1 for every right sensor.
  for (int i = 0; i < 12; ++i) {
    EXPECT_NEAR(response.readings(0).values(i), 1.0, 1e-12);
  }
  // Left sensors look away from the wall: nothing within R = 3.
  for (int i = 12; i < 24; ++i) EXPECT_EQ(response.readings(0).values(i), 3.0);
}

TEST_F(SimulatorServiceTest, SimulateSensorsNamesANaNObstacle) {
  v1::SimulateSensorsRequest bad = OneScene();
  bad.mutable_scenes(0)->add_obstacles()->set_x(std::nan(""));
  EXPECT_THAT(CallRpc(*simulator_, &Stub::SimulateSensors, bad),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("scenes[0].obstacles[0].x")));
}

TEST_F(SimulatorServiceTest, SimulateSensorsNamesAnUnknownEnvironment) {
  v1::SimulateSensorsRequest bad = OneScene();
  bad.mutable_environment()->set_name("maze");
  EXPECT_THAT(CallRpc(*simulator_, &Stub::SimulateSensors, bad),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("environment.name")));
}

v1::SimulateDynamicsRequest StopThenStraight() {
  v1::SimulateDynamicsRequest request;
  v1::Control* stop = request.add_controls();
  stop->set_go(0);
  stop->set_turn(1);
  v1::Control* straight = request.add_controls();
  straight->set_go(1);
  straight->set_turn(1);
  return request;
}

TEST_F(SimulatorServiceTest, SimulateDynamicsMovesByTheModel) {
  ROBOEMU_ASSERT_OK_AND_ASSIGN(
      v1::SimulateDynamicsResponse response,
      CallRpc(*simulator_, &Stub::SimulateDynamics, StopThenStraight()));
  ASSERT_THAT(response.movements(), SizeIs(2));
  EXPECT_EQ(response.movements(0).forward(), 0.0);
  // docs/model.md §5: (s, 0, 0).
  EXPECT_EQ(response.movements(1).forward(), 0.25);
  EXPECT_EQ(response.movements(1).dtheta(), 0.0);
}

TEST_F(SimulatorServiceTest, SimulateDynamicsNamesABadControl) {
  v1::SimulateDynamicsRequest request = StopThenStraight();
  request.mutable_controls(0)->set_go(2);
  EXPECT_THAT(CallRpc(*simulator_, &Stub::SimulateDynamics, request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "controls[0].go: must be 0 or 1, got 2"));
}

v1::RolloutRequest FourTurnsRight() {
  v1::RolloutRequest rollout;
  for (int i = 0; i < 4; ++i) {
    v1::Control* c = rollout.add_controls();
    c->set_go(1);
    c->set_turn(-1);
  }
  rollout.mutable_start()->set_y(2.0);
  rollout.mutable_environment();  // the straight wall
  return rollout;
}

TEST_F(SimulatorServiceTest, RolloutReturnsPosesAndReadings) {
  ROBOEMU_ASSERT_OK_AND_ASSIGN(
      v1::RolloutResponse poses,
      CallRpc(*simulator_, &Stub::Rollout, FourTurnsRight()));
  ASSERT_THAT(poses.poses(), SizeIs(5));
  EXPECT_NEAR(poses.poses(4).x(), 1.0, 1e-12);
  EXPECT_NEAR(poses.poses(4).y(), 2.0, 1e-12);
  ASSERT_THAT(poses.readings(), SizeIs(5));
  EXPECT_NEAR(poses.readings(4).values(0), 1.0, 1e-12);
}

TEST_F(SimulatorServiceTest, RolloutNamesABadDynamicsField) {
  v1::RolloutRequest rollout = FourTurnsRight();
  rollout.mutable_dynamics()->set_dist_per_interval(-1.0);
  EXPECT_THAT(CallRpc(*simulator_, &Stub::Rollout, rollout),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("dynamics.dist_per_interval")));
}

}  // namespace
}  // namespace roboemu::testing

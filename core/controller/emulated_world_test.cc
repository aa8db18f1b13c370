#include "core/controller/emulated_world.h"

#include <cmath>
#include <memory>
#include <vector>

#include "core/controller/task.h"
#include "core/controller/test_worlds.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

using ::testing::HasSubstr;
using testing_worlds::RandomEmulator;
using testing_worlds::SmoothPerSensor;

std::shared_ptr<const TrainedEmulator> Dynamics() {
  return testing_worlds::RandomDynamics(1);
}

// The readings and Jacobians of `world` at `poses`.
struct Read {
  MatrixXd readings;
  std::vector<MatrixXd> jacobians;
};
Read ReadAll(const EmulatedWorld& world, const std::vector<Pose>& poses,
             int vehicles) {
  Read r;
  EXPECT_TRUE(world.Readings(poses, vehicles, &r.readings, &r.jacobians).ok());
  return r;
}

// Max |a - b|: batched and single queries may round differently.
double Gap(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

MatrixXd QueryRow(const TrainedEmulator& e, std::vector<double> row) {
  MatrixXd in(1, row.size());
  for (size_t i = 0; i < row.size(); ++i) in(0, i) = row[i];
  MatrixXd out;
  EXPECT_TRUE(e.Query(in, &out, nullptr).ok());
  return out.transpose();
}

TEST(EmulatedWorldTest, OneVehicleIsReadAtTheMiddleOfTheXRange) {
  const Task task = *NamedTask("follow_wall");
  const auto sensors =
      RandomEmulator("en1", SmoothPerSensor(false), 8, 2, 0.5, 2);
  const EmulatedWorld world = *EmulatedWorld::Create(task, sensors, Dynamics());
  // en1's x range is [0, 6]; y in [0, 4.5] is clamped.
  const std::vector<Pose> poses = {
      {0.0, 2.2, 0.1}, {17.0, 2.2, 0.1}, {5.0, 7.0, -0.3}};
  const auto [readings, jacobians] = ReadAll(world, poses, 1);
  EXPECT_TRUE(readings.col(0) == readings.col(1));
  EXPECT_LT(Gap(readings.col(0), QueryRow(*sensors, {3.0, 2.2, 0.1})), 1e-12);
  EXPECT_LT(Gap(readings.col(2), QueryRow(*sensors, {3.0, 4.5, -0.3})), 1e-12);
  // No derivative along x, nor along y outside the range.
  EXPECT_EQ(jacobians[0].col(0).norm(), 0.0);
  EXPECT_GT(jacobians[0].col(1).norm(), 0.0);
  EXPECT_EQ(jacobians[2].col(1).norm(), 0.0);
}

TEST(EmulatedWorldTest, TwoVehiclesAreSlidAroundTheMiddle) {
  const Task task = *NamedTask("pass");
  const auto sensors =
      RandomEmulator("en3", SmoothPerSensor(true), 8, 2, 0.5, 3);
  const EmulatedWorld world = *EmulatedWorld::Create(task, sensors, Dynamics());
  // dx = 4: A at 3 - 2, B at 3 + 2; dx = 20 is clamped to 6.
  const std::vector<Pose> poses = {
      {10.0, 2.0, 0.1}, {14.0, 3.0, 3.0}, {0.0, 2.5, 0.0}, {20.0, 3.5, -3.1}};
  const auto [readings, jacobians] = ReadAll(world, poses, 2);
  EXPECT_LT(
      Gap(readings.col(0), QueryRow(*sensors, {1.0, 2.0, 0.1, 5.0, 3.0, 3.0})),
      1e-12);
  EXPECT_LT(
      Gap(readings.col(1), QueryRow(*sensors, {5.0, 3.0, 3.0, 1.0, 2.0, 0.1})),
      1e-12);
  EXPECT_LT(
      Gap(readings.col(2), QueryRow(*sensors, {0.0, 2.5, 0.0, 6.0, 3.5, -3.1})),
      1e-12);
  EXPECT_LT(
      Gap(readings.col(3), QueryRow(*sensors, {6.0, 3.5, -3.1, 0.0, 2.5, 0.0})),
      1e-12);
  ASSERT_EQ(jacobians[0].cols(), 6);
  // Only the offset matters: d / d x_A = -d / d x_B; clamped: none.
  EXPECT_TRUE(jacobians[0].col(0) == -jacobians[0].col(3));
  EXPECT_GT(jacobians[0].col(0).norm(), 0.0);
  EXPECT_EQ(jacobians[2].col(0).norm(), 0.0);
  EXPECT_EQ(jacobians[2].col(3).norm(), 0.0);
}

TEST(EmulatedWorldTest, JacobiansMatchFiniteDifferencesOfTheReadings) {
  const Task task = *NamedTask("pass");
  const auto sensors =
      RandomEmulator("en3", SmoothPerSensor(true), 8, 2, 0.5, 4);
  const EmulatedWorld world = *EmulatedWorld::Create(task, sensors, Dynamics());
  const std::vector<Pose> scene = {{2.0, 2.0, 0.1}, {5.5, 3.0, 3.0}};
  const auto [readings, jacobians] = ReadAll(world, scene, 2);
  const double h = 1e-6;
  for (int c = 0; c < 6; ++c) {
    std::vector<Pose> up = scene, down = scene;
    double* u = c % 3 == 0 ? &up[c / 3].x
                           : (c % 3 == 1 ? &up[c / 3].y : &up[c / 3].theta);
    double* d = c % 3 == 0 ? &down[c / 3].x
                           : (c % 3 == 1 ? &down[c / 3].y : &down[c / 3].theta);
    *u += h;
    *d -= h;
    MatrixXd ru, rd;
    ASSERT_TRUE(world.Readings(up, 2, &ru, nullptr).ok());
    ASSERT_TRUE(world.Readings(down, 2, &rd, nullptr).ok());
    const MatrixXd fd = (ru - rd) / (2 * h);
    for (int col = 0; col < 2; ++col) {
      for (int i = 0; i < 34; ++i) {
        EXPECT_NEAR(jacobians[col](i, c), fd(i, col),
                    1e-6 * (1 + std::abs(fd(i, col))));
      }
    }
  }
}

TEST(EmulatedWorldTest, MovementsAreTheDynamicsEmulatorsWithItsSlope) {
  const Task task = *NamedTask("follow_wall");
  const auto dynamics = Dynamics();
  const EmulatedWorld world = *EmulatedWorld::Create(
      task, RandomEmulator("en1", SmoothPerSensor(false), 8, 2, 0.5, 5),
      dynamics);
  const std::vector<Control> controls = {{1, 1, 0.0}, {1, -1, 0.3}};
  MatrixXd movements, d_angle;
  ASSERT_TRUE(world.Movements(controls, &movements, &d_angle).ok());
  EXPECT_LT(Gap(movements.col(1), QueryRow(*dynamics, {1, -1, 0.3})), 1e-12);
  const double h = 1e-6;
  const MatrixXd fd = (QueryRow(*dynamics, {1, -1, 0.3 + h}) -
                       QueryRow(*dynamics, {1, -1, 0.3 - h})) /
                      (2 * h);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(d_angle(i, 1), fd(i, 0), 1e-7);
}

TEST(EmulatedWorldTest, CreateChecksTheEmulatorsFitTheTask) {
  const Task follow = *NamedTask("follow_wall");
  const Task pass = *NamedTask("pass");
  const auto en1 = RandomEmulator("en1", SmoothPerSensor(false), 8, 2, 0.5, 6);
  const auto en3 = RandomEmulator("en3", SmoothPerSensor(true), 8, 2, 0.5, 7);
  EXPECT_THAT(EmulatedWorld::Create(pass, en1, Dynamics()).status().message(),
              HasSubstr("emulated_world.sensors: must have 1 obstructing"));
  EXPECT_THAT(EmulatedWorld::Create(follow, en3, Dynamics()).status().message(),
              HasSubstr("must have 0 obstructing vehicles"));
  EXPECT_THAT(
      EmulatedWorld::Create(follow, Dynamics(), Dynamics()).status().message(),
      HasSubstr("emulated_world.sensors: must be a sensors emulator"));
  EXPECT_THAT(EmulatedWorld::Create(follow, en1, en1).status().message(),
              HasSubstr("emulated_world.dynamics: must be a dynamics"));
  FollowWallOptions thick;
  thick.wall_thickness = 1.0;
  EXPECT_THAT(EmulatedWorld::Create(*MakeFollowWallTask(thick), en1, Dynamics())
                  .status()
                  .message(),
              HasSubstr("must be trained in the task's walls"));
}

TEST(EmulatedWorldTest, AMissingEmulatorIsTheAnalyticalModel) {
  const Task task = *NamedTask("pass");
  const AnalyticalWorld analytical =
      *AnalyticalWorld::Create(task, AnalyticalWorldOptions());
  const auto dynamics = Dynamics();
  const EmulatedWorld sensors_analytical =
      *EmulatedWorld::Create(task, nullptr, dynamics);
  const EmulatedWorld dynamics_analytical = *EmulatedWorld::Create(
      task, RandomEmulator("en3", SmoothPerSensor(true), 8, 2, 0.5, 8),
      nullptr);
  EXPECT_EQ(sensors_analytical.num_sensors(), analytical.num_sensors());
  const std::vector<Pose> scene = {{0.0, 2.5, 0.1}, {4.0, 2.6, 3.0}};
  MatrixXd got, want;
  std::vector<MatrixXd> got_j, want_j;
  ASSERT_TRUE(sensors_analytical.Readings(scene, 2, &got, &got_j).ok());
  ASSERT_TRUE(analytical.Readings(scene, 2, &want, &want_j).ok());
  EXPECT_EQ(got, want);
  EXPECT_EQ(got_j[1], want_j[1]);
  const std::vector<Control> controls = {{1, 1, 0.0}, {1, -1, 0.3}};
  MatrixXd movements, d_angle, exact, exact_d;
  ASSERT_TRUE(
      dynamics_analytical.Movements(controls, &movements, &d_angle).ok());
  ASSERT_TRUE(analytical.Movements(controls, &exact, &exact_d).ok());
  EXPECT_EQ(movements, exact);
  EXPECT_EQ(d_angle, exact_d);
  // The emulated part stays the emulator's.
  ASSERT_TRUE(
      sensors_analytical.Movements(controls, &movements, &d_angle).ok());
  EXPECT_LT(Gap(movements.col(1), QueryRow(*dynamics, {1, -1, 0.3})), 1e-12);
}

}  // namespace
}  // namespace roboemu

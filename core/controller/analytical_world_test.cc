#include "core/controller/analytical_world.h"

#include <cmath>
#include <vector>

#include "core/controller/task.h"
#include "core/world/dynamics.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

constexpr double kWt = 0.5;

AnalyticalWorld World(const Task& task) {
  absl::StatusOr<AnalyticalWorld> world = AnalyticalWorld::Create(task, {});
  EXPECT_TRUE(world.ok()) << world.status();
  return *std::move(world);
}

// docs/model.md §4's check (eq. 2.3): right sensor n next to the straight
// wall reads d = (y - WT)/cos t - a_n tan t - W/2, a_n = 2 - (n + 1/2) sep,
// so d d/dy = 1/cos t, d d/dt = ((y - WT) sin t - a_n) / cos^2 t and
// d d/dx = 0.
TEST(AnalyticalWorldTest, ReadingDerivativesMatchTheStraightWallFormula) {
  const Task task = *NamedTask("follow_wall");
  const AnalyticalWorld world = World(task);
  const std::vector<Pose> poses = {{3.0, 2.1, 0.15}, {-1.0, 1.8, -0.2}};
  MatrixXd readings;
  std::vector<MatrixXd> jacobians;
  ASSERT_TRUE(world.Readings(poses, 1, &readings, &jacobians).ok());
  ASSERT_EQ(readings.rows(), 34);
  ASSERT_EQ(jacobians.size(), 2u);
  const double sep = 2.5 / 12;
  for (int col = 0; col < 2; ++col) {
    const Pose& p = poses[col];
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    ASSERT_EQ(jacobians[col].cols(), 3);
    for (int n = 0; n < 12; ++n) {
      const double a = 2.0 - (n + 0.5) * sep;
      EXPECT_NEAR(readings(n, col), (p.y - kWt) / c - a * s / c - 0.5, 1e-12);
      EXPECT_NEAR(jacobians[col](n, 0), 0.0, 1e-9);
      EXPECT_NEAR(jacobians[col](n, 1), 1.0 / c, 1e-7);
      EXPECT_NEAR(jacobians[col](n, 2), ((p.y - kWt) * s - a) / (c * c), 1e-7);
    }
    // The left sensors see nothing: R, derivative 0.
    EXPECT_EQ(readings(12, col), 3.0);
    EXPECT_EQ(jacobians[col].row(12).norm(), 0.0);
  }
}

TEST(AnalyticalWorldTest, JumpsAreDifferentiatedOnTheirSmoothSide) {
  // Vehicle B's rear-right corner at exactly the line of A's front
  // sensor 0's beam: A at the origin heading +x, its front sensor 0 at
  // v = -0.4. B heading +x with its right side at y = -0.4 and its rear
  // bumper 2 m ahead of A's front: the beam grazes B's side (a closed
  // segment) and reads 2.0. Moving B up by a hair, the beam misses it and
  // reads R: a jump, so d / d y_B is taken below (0: B's side slides along
  // the beam).
  PassOptions near;
  near.b_x = {0.0, 30.0};
  const Task task = *MakePassTask(near);
  const AnalyticalWorld world = World(task);
  const std::vector<Pose> scene = {{0.0, 10.0, 0.0}, {4.5, 10.1, 0.0}};
  MatrixXd readings;
  std::vector<MatrixXd> jacobians;
  ASSERT_TRUE(world.Readings(scene, 2, &readings, &jacobians).ok());
  EXPECT_NEAR(readings(24, 0), 2.0, 1e-12);
  ASSERT_EQ(jacobians[0].cols(), 6);
  EXPECT_EQ(jacobians[0](24, 4), 0.0);
  // Moving B back along x moves the hit point: d reading / d x_B = 1.
  EXPECT_NEAR(jacobians[0](24, 3), 1.0, 1e-7);
  // And A's own forward motion: -1.
  EXPECT_NEAR(jacobians[0](24, 0), -1.0, 1e-7);
}

TEST(AnalyticalWorldTest, MovementDerivativesByAngle) {
  const Task task = *NamedTask("follow_wall");
  const AnalyticalWorld world = World(task);
  const std::vector<Control> controls = {
      {1, 1, 0.0}, {1, 1, 0.3}, {1, -1, 0.3}, {1, 1, 5e-8}};
  MatrixXd movements, d_angle;
  ASSERT_TRUE(world.Movements(controls, &movements, &d_angle).ok());
  // Straight: (s, 0, 0), no derivative.
  EXPECT_EQ(movements(0, 0), 0.25);
  EXPECT_EQ(d_angle.col(0).norm(), 0.0);
  for (int j = 1; j < 4; ++j) {
    const Movement m = ComputeMovement(task.dynamics, controls[j]);
    EXPECT_EQ(movements(0, j), m.forward);
    EXPECT_EQ(movements(1, j), m.left);
    EXPECT_EQ(movements(2, j), m.dtheta);
    // A wider central difference of the exact movement.
    Control up = controls[j], down = controls[j];
    const double h = controls[j].angle * 1e-3;
    up.angle += h;
    down.angle -= h;
    const Movement a = ComputeMovement(task.dynamics, up);
    const Movement b = ComputeMovement(task.dynamics, down);
    EXPECT_NEAR(d_angle(0, j), (a.forward - b.forward) / (2 * h), 1e-5);
    EXPECT_NEAR(d_angle(1, j), (a.left - b.left) / (2 * h), 1e-5);
    EXPECT_NEAR(d_angle(2, j), (a.dtheta - b.dtheta) / (2 * h), 1e-5);
  }
  // Left and right turns mirror each other.
  EXPECT_EQ(d_angle(0, 1), d_angle(0, 2));
  EXPECT_EQ(d_angle(1, 1), -d_angle(1, 2));
}

TEST(AnalyticalWorldTest, RejectsBadArguments) {
  const Task task = *NamedTask("follow_wall");
  AnalyticalWorldOptions options;
  options.step = 0.0;
  EXPECT_FALSE(AnalyticalWorld::Create(task, options).ok());
  const AnalyticalWorld world = World(task);
  MatrixXd readings, d;
  const std::vector<Pose> three(3);
  EXPECT_FALSE(world.Readings(three, 2, &readings, nullptr).ok());
  const std::vector<Control> bad = {{1, 1, 0.7}};
  EXPECT_FALSE(world.Movements(bad, &readings, &d).ok());
}

}  // namespace
}  // namespace roboemu

#include "core/controller/task.h"

#include <cmath>
#include <vector>

#include "core/base/geometry.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

using ::testing::HasSubstr;

Task MustTask(absl::string_view name) {
  absl::StatusOr<Task> task = NamedTask(name);
  EXPECT_TRUE(task.ok()) << task.status();
  return *task;
}

// A trajectory of K + 1 scenes, every one equal to `scene`.
Trajectory Constant(const Task& task, const Scene& scene) {
  Trajectory t;
  t.poses.assign(task.steps + 1, scene);
  return t;
}

TEST(TaskTest, FollowWallHasTheDocumentsDefaults) {
  const Task task = MustTask("follow_wall");
  EXPECT_EQ(task.kind, TaskKind::kFollowWall);
  EXPECT_EQ(task.steps, 100);
  ASSERT_EQ(task.environment.walls.size(), 1u);
  EXPECT_EQ(task.environment.walls[0].offset, 0.5);
  ASSERT_EQ(task.vehicles.size(), 1u);
  EXPECT_EQ(task.vehicles[0].lane_heading, 0.0);
  EXPECT_EQ(task.vehicles[0].y.lo, 2.0);  // WT + 1.5
  EXPECT_EQ(task.vehicles[0].y.hi, 3.5);  // WT + 3
  EXPECT_EQ(task.target_y, 2.0);
  EXPECT_EQ(task.final_steps, 20);
  EXPECT_EQ(task.y_tolerance, 0.3);
  EXPECT_EQ(task.heading_tolerance, 0.1);
}

TEST(TaskTest, PassHasTwoVehiclesOnOpposedLanes) {
  const Task task = MustTask("pass");
  EXPECT_EQ(task.steps, 120);
  ASSERT_EQ(task.vehicles.size(), 2u);
  EXPECT_EQ(task.vehicles[0].lane_heading, 0.0);
  EXPECT_EQ(task.vehicles[1].lane_heading, kPi);
  EXPECT_EQ(task.vehicles[1].x.lo, 18.0);
  EXPECT_EQ(task.vehicles[1].x.hi, 22.0);
  EXPECT_EQ(task.min_progress, 24.0);
}

TEST(TaskTest, ScenesAreDrawnInTheirRangesAndRepeatWithTheSeed) {
  const Task task = MustTask("pass");
  const std::vector<Scene> scenes = SampleStartScenes(task, 500, 7);
  for (const Scene& s : scenes) {
    ASSERT_EQ(s.size(), 2u);
    EXPECT_EQ(s[0].x, 0.0);
    EXPECT_GE(s[1].x, 18.0);
    EXPECT_LT(s[1].x, 22.0);
    for (const Pose& p : s) {
      EXPECT_GE(p.y, 2.0);
      EXPECT_LT(p.y, 3.5);
    }
    EXPECT_LE(std::abs(s[0].theta), 0.2);
    EXPECT_LE(std::abs(WrapAngle(s[1].theta - kPi)), 0.2 + 1e-15);
  }
  const std::vector<Scene> again = SampleStartScenes(task, 500, 7);
  EXPECT_EQ(again[499][1].x, scenes[499][1].x);
  EXPECT_NE(SampleStartScenes(task, 1, 8)[0][1].x, scenes[0][1].x);
}

TEST(TaskTest, FollowWallSucceedsOnlyInsideTheTolerances) {
  const Task task = MustTask("follow_wall");
  // On target for the whole run.
  Trajectory t = Constant(task, {{0.0, 2.0, 0.0}});
  TaskOutcome o = ScoreTrajectory(task, t);
  EXPECT_TRUE(o.success);
  EXPECT_EQ(o.error, 0.0);
  // 0.25 off on the last 20 poses: inside 0.3; the earlier poses do not count.
  for (int k = 0; k <= 100; ++k) t.poses[k][0].y = k < 81 ? 5.0 : 2.25;
  o = ScoreTrajectory(task, t);
  EXPECT_TRUE(o.success);
  EXPECT_NEAR(o.error, 0.25, 1e-15);
  // Pose 81 is the 20th from the end: 0.35 off there fails.
  t.poses[81][0].y = 2.35;
  o = ScoreTrajectory(task, t);
  EXPECT_FALSE(o.success);
  EXPECT_NEAR(o.error, (19 * 0.25 + 0.35) / 20, 1e-15);
  // The heading rule: 0.11 rad off at the last pose fails.
  t = Constant(task, {{0.0, 2.0, 0.0}});
  t.poses[100][0].theta = -0.11;
  EXPECT_FALSE(ScoreTrajectory(task, t).success);
  t.poses[100][0].theta = 0.09;
  EXPECT_TRUE(ScoreTrajectory(task, t).success);
  // A collision fails whatever the poses.
  t.collided = true;
  o = ScoreTrajectory(task, t);
  EXPECT_FALSE(o.success);
  EXPECT_TRUE(o.collided);
}

TEST(TaskTest, PassNeedsProgressOfEveryVehicleAlongItsLane) {
  const Task task = MustTask("pass");
  Trajectory t = Constant(task, {{0.0, 2.0, 0.0}, {20.0, 3.5, kPi}});
  t.poses.back() = {{24.5, 2.0, 0.0}, {-5.0, 3.5, kPi}};
  TaskOutcome o = ScoreTrajectory(task, t);
  EXPECT_TRUE(o.success);
  EXPECT_NEAR(o.error, (24.5 + 25.0) / 2, 1e-12);
  // B moved only 23.5 to the left.
  t.poses.back()[1].x = -3.5;
  o = ScoreTrajectory(task, t);
  EXPECT_FALSE(o.success);
  EXPECT_NEAR(o.error, (24.5 + 23.5) / 2, 1e-12);
  // A driving the wrong way has negative progress.
  t.poses.back() = {{-24.5, 2.0, kPi}, {-5.0, 3.5, kPi}};
  o = ScoreTrajectory(task, t);
  EXPECT_FALSE(o.success);
  EXPECT_NEAR(o.error, (-24.5 + 25.0) / 2, 1e-12);
  t.poses.back() = {{24.5, 2.0, 0.0}, {-5.0, 3.5, kPi}};
  t.collided = true;
  EXPECT_FALSE(ScoreTrajectory(task, t).success);
}

TEST(TaskTest, OptionsAreConfigurableAndValidated) {
  FollowWallOptions fw;
  fw.wall_thickness = 1.0;
  fw.target_above_wall = 2.0;
  fw.steps = 50;
  absl::StatusOr<Task> task = MakeFollowWallTask(fw);
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(task->target_y, 3.0);
  EXPECT_EQ(task->vehicles[0].y.lo, 2.5);
  EXPECT_EQ(task->environment.walls[0].offset, 1.0);

  fw.final_steps = 51;
  EXPECT_THAT(MakeFollowWallTask(fw).status().message(),
              HasSubstr("task.final_steps: must be in [1, 50], got 51"));
  PassOptions pass;
  pass.steps = 0;
  EXPECT_THAT(MakePassTask(pass).status().message(),
              HasSubstr("task.steps: must be >= 1, got 0"));
  pass = PassOptions();
  pass.b_x = {22.0, 18.0};
  EXPECT_THAT(MakePassTask(pass).status().message(),
              HasSubstr("task.vehicles[1].x: lo must be <= hi"));
  pass = PassOptions();
  pass.dynamics.steer_scale = 0.5;
  EXPECT_THAT(MakePassTask(pass).status().message(),
              HasSubstr("dynamics.steer_scale"));
  EXPECT_THAT(NamedTask("park").status().message(),
              HasSubstr("task.name: must be follow_wall or pass"));
}

}  // namespace
}  // namespace roboemu

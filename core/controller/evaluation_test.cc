#include "core/controller/evaluation.h"

#include <cmath>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/controller/steering_policy.h"
#include "core/controller/task.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

using ::testing::HasSubstr;

// Steers every vehicle by the same constant angle.
class ConstantSteer : public SteeringPolicy {
 public:
  explicit ConstantSteer(double steer) : steer_(steer) {}
  void Steer(const Eigen::Ref<const MatrixXd>&,
             Eigen::Ref<VectorXd> steer) const override {
    steer.setConstant(steer_);
  }

 private:
  double steer_;
};

TEST(EvaluationTest, StraightOnTheTargetLineSucceeds) {
  const Task task = *NamedTask("follow_wall");
  const std::vector<Scene> start = {{{0.0, 2.0, 0.0}}};
  // 0.019 is below straight_below: straight motion, 0.25 per step.
  absl::StatusOr<std::vector<Trajectory>> t =
      RolloutOnModel(task, ConstantSteer(0.019), start, {}, nullptr);
  ASSERT_TRUE(t.ok()) << t.status();
  ASSERT_EQ((*t)[0].poses.size(), 101u);
  EXPECT_NEAR((*t)[0].poses[100][0].x, 25.0, 1e-12);
  EXPECT_EQ((*t)[0].poses[100][0].y, 2.0);
  EXPECT_FALSE((*t)[0].collided);
  absl::StatusOr<EvaluationResult> r =
      EvaluatePolicy(task, ConstantSteer(0.019), start, {}, nullptr);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->success_rate, 1.0);
  EXPECT_EQ(r->mean_error, 0.0);
}

TEST(EvaluationTest, SteeringHardEitherWayFailsFollowWall) {
  const Task task = *NamedTask("follow_wall");
  const std::vector<Scene> scenes = SampleStartScenes(task, 40, 3);
  // Hard left: circles of radius 5.1 away from the wall, never on target.
  absl::StatusOr<EvaluationResult> left =
      EvaluatePolicy(task, ConstantSteer(0.6), scenes, {}, nullptr);
  ASSERT_TRUE(left.ok());
  EXPECT_EQ(left->success_rate, 0.0);
  // Hard right: into the wall within a quarter circle.
  absl::StatusOr<EvaluationResult> right =
      EvaluatePolicy(task, ConstantSteer(-0.6), scenes, {}, nullptr);
  ASSERT_TRUE(right.ok());
  EXPECT_EQ(right->success_rate, 0.0);
  EXPECT_EQ(right->collision_rate, 1.0);
}

TEST(EvaluationTest, PassCollidesHeadOnAndSucceedsOnSeparateLanes) {
  const Task task = *NamedTask("pass");
  const std::vector<Scene> same_line = {{{0.0, 2.5, 0.0}, {20.0, 2.5, kPi}}};
  absl::StatusOr<EvaluationResult> r =
      EvaluatePolicy(task, ConstantSteer(0.0), same_line, {}, nullptr);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->collision_rate, 1.0);
  EXPECT_EQ(r->success_rate, 0.0);
  // One lane each: 120 straight steps of 0.25 m, 30 m of progress.
  const std::vector<Scene> lanes = {{{0.0, 2.0, 0.0}, {20.0, 3.5, kPi}}};
  r = EvaluatePolicy(task, ConstantSteer(0.0), lanes, {}, nullptr);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->collision_rate, 0.0);
  EXPECT_EQ(r->success_rate, 1.0);
  EXPECT_NEAR(r->mean_error, 30.0, 1e-9);
}

TEST(EvaluationTest, SameResultsOnOneTwoAndEightThreads) {
  const Task task = *NamedTask("pass");
  const std::vector<Scene> scenes = SampleStartScenes(task, 50, 9);
  EvaluationOptions options;
  options.chunk_scenes = 4;
  const absl::StatusOr<std::vector<Trajectory>> inline_run =
      RolloutOnModel(task, ConstantSteer(0.1), scenes, options, nullptr);
  ASSERT_TRUE(inline_run.ok());
  for (int threads : {1, 2, 8}) {
    ThreadPool pool(threads);
    const absl::StatusOr<std::vector<Trajectory>> run =
        RolloutOnModel(task, ConstantSteer(0.1), scenes, options, &pool);
    ASSERT_TRUE(run.ok());
    for (size_t s = 0; s < scenes.size(); ++s) {
      const Pose& a = (*run)[s].poses.back()[1];
      const Pose& b = (*inline_run)[s].poses.back()[1];
      EXPECT_EQ(a.x, b.x);
      EXPECT_EQ(a.y, b.y);
      EXPECT_EQ(a.theta, b.theta);
      EXPECT_EQ((*run)[s].collided, (*inline_run)[s].collided);
    }
  }
}

TEST(EvaluationTest, FirstCollisionStepIsTheFirstPoseInAWall) {
  const Task task = *NamedTask("follow_wall");
  // The wall's face is y = WT = 0.5 and the body W/2 = 0.5 m to either
  // side of the axle: an axle 3 m up is clear, one at y = 0.5 in the wall.
  Trajectory t;
  t.poses = {{{0, 3, 0}}, {{1, 3, 0}}, {{2, 0.5, 0}}, {{3, 3, 0}}};
  EXPECT_EQ(FirstCollisionStep(task, t), 2);
  t.poses[2] = {{2, 3, 0}};
  EXPECT_EQ(FirstCollisionStep(task, t), -1);
  // The start pose is not an update.
  t.poses[0] = {{0, 0.5, 0}};
  EXPECT_EQ(FirstCollisionStep(task, t), -1);
}

TEST(EvaluationTest, RejectsScenesOfTheWrongShape) {
  const Task task = *NamedTask("pass");
  const std::vector<Scene> one_vehicle = {{{0.0, 2.0, 0.0}}};
  EXPECT_THAT(EvaluatePolicy(task, ConstantSteer(0.0), one_vehicle, {}, nullptr)
                  .status()
                  .message(),
              HasSubstr("evaluation.scenes[0]: must hold 2 vehicles, got 1"));
  EXPECT_THAT(EvaluatePolicy(task, ConstantSteer(0.0), {}, {}, nullptr)
                  .status()
                  .message(),
              HasSubstr("evaluation.scenes: must not be empty"));
}

}  // namespace
}  // namespace roboemu

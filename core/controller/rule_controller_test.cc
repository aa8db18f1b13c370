#include "core/controller/rule_controller.h"

#include <vector>

#include "core/controller/evaluation.h"
#include "core/controller/steering_policy.h"
#include "core/controller/task.h"
#include "core/world/vehicle.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

RuleController Rule() {
  absl::StatusOr<RuleController> rule =
      RuleController::Create(VehicleGeometry(), 0.6, {});
  EXPECT_TRUE(rule.ok()) << rule.status();
  return *std::move(rule);
}

// Inputs with every right sensor (0-11) reading `right`, every left sensor
// (12-23) `left`, the rest R, and the lane straight ahead.
VectorXd Inputs(double right, double left) {
  std::vector<double> readings(34, 3.0);
  for (int i = 0; i < 12; ++i) readings[i] = right;
  for (int i = 12; i < 24; ++i) readings[i] = left;
  VectorXd column(36);
  FillControllerInputs(readings, 0.0, 0.0, column);
  return column;
}

double SteerFor(const RuleController& rule, const VectorXd& column) {
  VectorXd steer(1);
  rule.Steer(column, steer);
  return steer(0);
}

TEST(RuleControllerTest, HoldsTheWallsSideDistance) {
  const RuleController rule = Rule();
  // Parallel, right side 1.0 from the wall: straight on.
  EXPECT_EQ(SteerFor(rule, Inputs(1.0, 3.0)), 0.0);
  // Too close on the right: full left; too far: full right.
  EXPECT_EQ(SteerFor(rule, Inputs(0.5, 3.0)), 0.6);
  EXPECT_EQ(SteerFor(rule, Inputs(1.8, 3.0)), -0.6);
  // The wall on the left is held at 2.5, and the right side decides first.
  EXPECT_EQ(SteerFor(rule, Inputs(3.0, 2.5)), 0.0);
  EXPECT_EQ(SteerFor(rule, Inputs(3.0, 1.0)), -0.6);
  EXPECT_EQ(SteerFor(rule, Inputs(1.0, 0.5)), 0.0);
  // Nothing in sight: back to the lane's heading. Heading 0.3 off the lane
  // (to the left of it) turns right.
  std::vector<double> open(34, 3.0);
  VectorXd column(36);
  FillControllerInputs(open, 0.3, 0.0, column);
  EXPECT_EQ(SteerFor(rule, column), -0.6);
  FillControllerInputs(open, 0.03, 0.0, column);
  EXPECT_EQ(SteerFor(rule, column), 0.0);
}

TEST(RuleControllerTest, RejectsBadOptions) {
  RuleControllerOptions options;
  options.distance_gain = -1.0;
  EXPECT_EQ(RuleController::Create(VehicleGeometry(), 0.6, options)
                .status()
                .message(),
            "rule.distance_gain: must be >= 0, got -1");
  EXPECT_FALSE(RuleController::Create(VehicleGeometry(), 0.0, {}).ok());
}

// Measured on these 200 scenes: 100 % on both tasks, no collisions; on
// 1,000 others 100 % and 99.3 % (docs/model.md §10: 98.7 % and 99.7 %).
TEST(RuleControllerTest, SucceedsOnMostScenesOfBothTasks) {
  for (const char* name : {"follow_wall", "pass"}) {
    const Task task = *NamedTask(name);
    const std::vector<Scene> scenes = SampleStartScenes(task, 200, 2024);
    absl::StatusOr<EvaluationResult> r =
        EvaluatePolicy(task, Rule(), scenes, {}, nullptr);
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_GE(r->success_rate, 0.97) << name;
    EXPECT_EQ(r->collision_rate, 0.0) << name;
  }
}

}  // namespace
}  // namespace roboemu

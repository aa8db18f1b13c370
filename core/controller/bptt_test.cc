#include "core/controller/bptt.h"

#include <cmath>
#include <memory>
#include <vector>

#include "core/base/random.h"
#include "core/base/thread_pool.h"
#include "core/controller/analytical_world.h"
#include "core/controller/task.h"
#include "core/controller/test_worlds.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

using ::testing::HasSubstr;
using testing_worlds::Moved;
using testing_worlds::RandomController;
using testing_worlds::RandomWorld;

double Cost(const Task& task, const TrainingWorld& world, const Controller& c,
            const std::vector<Scene>& scenes, const BpttOptions& options) {
  absl::StatusOr<RolloutGradient> r = ComputeRolloutGradient(
      task, world, c, scenes, options, nullptr, /*with_gradient=*/false);
  EXPECT_TRUE(r.ok()) << r.status();
  return r->cost;
}

// One step of a controller whose steer is 0 (every weight 0) on the
// analytical model of a named task. The relaxed movement blends in s =
// sigmoid(-0.02 / 0.005) = sigmoid(-4) of a left turn at kMinTurnAngle.
struct OneStraightStep {
  explicit OneStraightStep(const char* name)
      : task(*NamedTask(name)),
        world(*AnalyticalWorld::Create(task, {})),
        c(*Controller::Create(ControllerOptionsFor(task), Zero(task))) {
    options.steps = 1;
  }
  static NetworkWeights Zero(const Task& task) {
    NetworkWeights zero = RandomController(task, 1).network();
    zero.weights.setZero();
    return zero;
  }
  double CostOf(const std::vector<Scene>& scenes,
                const BpttOptions& with) const {
    return Cost(task, world, c, scenes, with);
  }
  const Task task;
  const AnalyticalWorld world;
  const Controller c;
  BpttOptions options;
  const double s = 1.0 / (1.0 + std::exp(4.0));
  const Movement turn = ComputeMovement(task.dynamics, {1, 1, kMinTurnAngle});
};

// Compares the BPTT gradient with central differences of the rollout cost
// along random directions and along single weights of every layer.
void ExpectGradientMatchesFiniteDifferences(const Task& task,
                                            const TrainingWorld& world,
                                            const Controller& c,
                                            const std::vector<Scene>& scenes,
                                            const BpttOptions& options) {
  absl::StatusOr<RolloutGradient> r =
      ComputeRolloutGradient(task, world, c, scenes, options, nullptr);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_NEAR(r->cost, Cost(task, world, c, scenes, options), 1e-15);
  const int n = c.num_parameters();
  ASSERT_EQ(r->gradient.size(), n);
  ASSERT_GT(r->gradient.norm(), 0.0);
  Rng rng(99);
  std::vector<VectorXd> directions;
  for (int i = 0; i < 3; ++i) {
    VectorXd d(n);
    for (int j = 0; j < n; ++j) d(j) = Uniform(rng, -1.0, 1.0);
    directions.push_back(d / d.norm());
  }
  // The first weight of layer 1 (reads r0), of layer 2 and the output bias.
  for (int index : {0, 37 * 32 + 5, n - 1}) {
    directions.push_back(VectorXd::Unit(n, index));
  }
  const double h = 1e-5;
  for (const VectorXd& d : directions) {
    const double fd = (Cost(task, world, Moved(c, d, h), scenes, options) -
                       Cost(task, world, Moved(c, d, -h), scenes, options)) /
                      (2 * h);
    const double bptt = r->gradient.dot(d);
    EXPECT_NEAR(bptt, fd, 1e-5 * std::abs(fd) + 1e-9)
        << "relative " << (bptt - fd) / fd;
  }
}

TEST(BpttTest, GradientMatchesFiniteDifferencesOnTheAnalyticalModel) {
  const Task task = *NamedTask("follow_wall");
  const AnalyticalWorld world = *AnalyticalWorld::Create(task, {});
  BpttOptions options;
  options.steps = 40;
  ExpectGradientMatchesFiniteDifferences(task, world, RandomController(task, 1),
                                         SampleStartScenes(task, 4, 2),
                                         options);
}

TEST(BpttTest, GradientMatchesFiniteDifferencesThroughEmulators) {
  // follow_wall (en1-like), and pass (en3-like) with B 5-8 m ahead, so that
  // the vehicles read each other within the 40 steps.
  PassOptions near;
  near.b_x = {5.0, 8.0};
  const Task tasks[] = {*NamedTask("follow_wall"), *MakePassTask(near)};
  BpttOptions options;
  options.steps = 40;
  uint64_t seed = 3;
  for (const Task& task : tasks) {
    // 4 scenes of one vehicle, 3 of two.
    const int scenes = task.vehicles.size() == 1 ? 4 : 3;
    ExpectGradientMatchesFiniteDifferences(
        task, RandomWorld(task, seed), RandomController(task, seed + 2),
        SampleStartScenes(task, scenes, seed + 3), options);
    seed += 4;
  }
}

TEST(BpttTest, ClearanceGradientMatchesFiniteDifferences) {
  // pass with B's nose 3.5-4.5 m ahead of A's and a margin of 2 m, so
  // that the two bodies come within it; the clearance term alone, then
  // with the others.
  PassOptions near;
  near.b_x = {4.0, 5.0};
  const Task task = *MakePassTask(near);
  const AnalyticalWorld analytical = *AnalyticalWorld::Create(task, {});
  const EmulatedWorld emulated = RandomWorld(task, 21);
  const TrainingWorld* worlds[] = {&analytical, &emulated};
  const std::vector<Scene> scenes = SampleStartScenes(task, 3, 22);
  BpttOptions options;
  options.steps = 40;
  options.cost.clearance_weight = 2.0;
  options.cost.clearance_margin = 2.0;
  BpttOptions alone = options;
  alone.cost = RolloutCostOptions();
  alone.cost.lateral_weight = alone.cost.heading_weight = 0.0;
  alone.cost.smoothness_weight = alone.cost.proximity_weight = 0.0;
  alone.cost.commitment_weight = 0.0;
  alone.cost.clearance_weight = 2.0;
  alone.cost.clearance_margin = 2.0;
  uint64_t seed = 23;
  for (const TrainingWorld* world : worlds) {
    const Controller c = RandomController(task, seed++);
    ASSERT_GT(Cost(task, *world, c, scenes, alone), 0.0);
    ExpectGradientMatchesFiniteDifferences(task, *world, c, scenes, alone);
    ExpectGradientMatchesFiniteDifferences(task, *world, c, scenes, options);
  }
}

TEST(BpttTest, ClearanceTermOfOneStepNoseToTail) {
  // Both vehicles, with the same heading, make the same relaxed movement,
  // turning by delta = s dtheta. B's axle stays 3 ahead of A's in the
  // world, 3 cos(delta) along their new heading: the clearance is
  // 3 cos(delta) - 2.5, nose to tail. The term is scale * w * (margin -
  // clearance)^2 with scale = 1 / (1 scene * 2 vehicles * 1 step).
  const OneStraightStep one("pass");
  BpttOptions with = one.options;
  with.cost.clearance_weight = 2.0;
  with.cost.clearance_margin = 1.0;
  const std::vector<Scene> scene = {{{0.0, 2.0, 0.0}, {3.0, 2.0, 0.0}}};
  const double delta = one.s * one.turn.dtheta;
  const double gap = 1.0 - (3.0 * std::cos(delta) - 2.5);
  EXPECT_NEAR(one.CostOf(scene, with) - one.CostOf(scene, one.options),
              0.5 * 2.0 * gap * gap, 1e-14);
  // Beyond the margin the term is 0.
  with.cost.clearance_margin = 0.4;
  EXPECT_EQ(one.CostOf(scene, with), one.CostOf(scene, one.options));
}

TEST(BpttTest, BitIdenticalOnOneTwoAndEightThreads) {
  const Task task = *NamedTask("pass");
  const AnalyticalWorld world = *AnalyticalWorld::Create(task, {});
  const Controller c = RandomController(task, 11);
  const std::vector<Scene> scenes = SampleStartScenes(task, 10, 12);
  BpttOptions options;
  options.steps = 30;
  options.chunk_scenes = 2;
  const absl::StatusOr<RolloutGradient> inline_run =
      ComputeRolloutGradient(task, world, c, scenes, options, nullptr);
  ASSERT_TRUE(inline_run.ok()) << inline_run.status();
  for (int threads : {1, 2, 8}) {
    ThreadPool pool(threads);
    const absl::StatusOr<RolloutGradient> run =
        ComputeRolloutGradient(task, world, c, scenes, options, &pool);
    ASSERT_TRUE(run.ok());
    EXPECT_EQ(run->cost, inline_run->cost) << threads;
    EXPECT_TRUE(run->gradient == inline_run->gradient) << threads;
  }
}

TEST(BpttTest, TruncationCutsTheGradientThroughThePoses) {
  const Task task = *NamedTask("follow_wall");
  const AnalyticalWorld world = *AnalyticalWorld::Create(task, {});
  const Controller c = RandomController(task, 13);
  const std::vector<Scene> scenes = SampleStartScenes(task, 3, 14);
  BpttOptions full;
  full.steps = 30;
  const RolloutGradient all =
      *ComputeRolloutGradient(task, world, c, scenes, full, nullptr);
  // A window as long as the rollout truncates nothing.
  BpttOptions window = full;
  window.window = 30;
  const RolloutGradient same =
      *ComputeRolloutGradient(task, world, c, scenes, window, nullptr);
  EXPECT_EQ(same.cost, all.cost);
  EXPECT_TRUE(same.gradient == all.gradient);
  // Windows of 10 steps: the same cost, another gradient. The last window
  // sees the same adjoints as the full pass, so a rollout of 10 steps in
  // one window equals its untruncated gradient.
  window.window = 10;
  const RolloutGradient cut =
      *ComputeRolloutGradient(task, world, c, scenes, window, nullptr);
  EXPECT_EQ(cut.cost, all.cost);
  EXPECT_GT((cut.gradient - all.gradient).norm(), 1e-6 * all.gradient.norm());
  BpttOptions short_run = full;
  short_run.steps = 10;
  BpttOptions short_window = short_run;
  short_window.window = 10;
  EXPECT_TRUE(ComputeRolloutGradient(task, world, c, scenes, short_run, nullptr)
                  ->gradient == ComputeRolloutGradient(task, world, c, scenes,
                                                       short_window, nullptr)
                                    ->gradient);
}

TEST(BpttTest, OneStepOnTheLaneCostsOnlyTheRelaxationsDrift) {
  // On the lane (y = WT + 1.5, heading 0) the readings (1.0 on the right)
  // are above the margin, but the relaxed movement blends in s of a left
  // turn.
  OneStraightStep one("follow_wall");
  one.options.cost.smoothness_weight = 0.0;
  const std::vector<Scene> on_lane = {{{0.0, 2.0, 0.0}}};
  const RolloutGradient r = *ComputeRolloutGradient(
      one.task, one.world, one.c, on_lane, one.options, nullptr);
  // After one step the pose is (1 - s) straight + s turn: y = 2 + s * left,
  // theta = s * dtheta.
  const double s = one.s;
  const double dy = s * one.turn.left, dtheta = s * one.turn.dtheta;
  // Plus the commitment term, 0.05 * 4 s (1 - s).
  EXPECT_NEAR(r.cost,
              dy * dy + 2.0 * (1.0 - std::cos(dtheta)) + 0.2 * s * (1.0 - s),
              1e-12);
}

TEST(BpttTest, RejectsBadOptionsAndScenes) {
  const Task task = *NamedTask("pass");
  const AnalyticalWorld world = *AnalyticalWorld::Create(task, {});
  const Controller c = RandomController(task, 1);
  BpttOptions options;
  options.window = -1;
  EXPECT_THAT(
      ComputeRolloutGradient(task, world, c, SampleStartScenes(task, 1, 1),
                             options, nullptr)
          .status()
          .message(),
      HasSubstr("bptt.window: must be >= 0, got -1"));
  options = BpttOptions();
  options.cost.temperature = 0.0;
  EXPECT_THAT(ValidateBpttOptions(options).message(),
              HasSubstr("bptt.cost.temperature: must be > 0"));
  const std::vector<Scene> one = {{{0.0, 2.0, 0.0}}};
  EXPECT_THAT(ComputeRolloutGradient(task, world, c, one, {}, nullptr)
                  .status()
                  .message(),
              HasSubstr("bptt.scenes[0]: must hold 2 vehicles, got 1"));
}

}  // namespace
}  // namespace roboemu

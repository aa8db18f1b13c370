#include "core/controller/controller_trainer.h"

#include <atomic>
#include <map>
#include <string>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/controller/analytical_world.h"
#include "core/controller/bptt.h"
#include "core/controller/evaluation.h"
#include "core/controller/task.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

using ::testing::HasSubstr;

// A short run: 40 Adam steps of 6 scenes, K = 20 then 30.
ControllerTrainingOptions Small(const Task& task) {
  ControllerTrainingOptions o;
  o.controller = ControllerOptionsFor(task);
  o.controller.hidden_units = 8;
  o.batch_scenes = 6;
  o.stages = {{20, 20}, {20, 30, 0.01}};
  o.bptt.chunk_scenes = 2;
  o.validation_scenes = 10;
  o.report_every = 10;
  return o;
}

struct Fixture {
  Task task = *NamedTask("follow_wall");
  AnalyticalWorld world = *AnalyticalWorld::Create(task, {});
};

absl::StatusOr<ControllerTrainingResult> Train(
    const Fixture& f, const ControllerTrainingOptions& o, ThreadPool* pool,
    const ControllerTrainingHooks& hooks = {}) {
  return TrainController(f.task, f.world, o, pool, hooks);
}

TEST(ControllerTrainerTest, LowersTheRolloutCost) {
  const Fixture f;
  ControllerTrainingOptions o = Small(f.task);
  o.stages = {{60, 30}};
  o.report_every = 60;
  std::vector<ControllerTrainingReport> reports;
  ControllerTrainingHooks hooks;
  hooks.progress = [&](const ControllerTrainingReport& r) {
    reports.push_back(r);
  };
  absl::StatusOr<ControllerTrainingResult> r = Train(f, o, nullptr, hooks);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->steps, 60);
  EXPECT_EQ(r->stop_reason, StopReason::kMaxCycles);
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].step, 60);
  EXPECT_EQ(reports[0].rollout_steps, 30);
  // The cost of the first and of the trained weights on the same scenes.
  const std::vector<Scene> scenes = SampleStartScenes(f.task, 20, 5);
  BpttOptions bptt;
  bptt.steps = 30;
  Rng rng(o.seed);
  const Controller initial =
      *Controller::CreateInitial(o.controller, o.output_init_range, rng);
  const Controller trained = *Controller::Create(o.controller, r->network);
  const double before =
      ComputeRolloutGradient(f.task, f.world, initial, scenes, bptt, nullptr)
          ->cost;
  const double after =
      ComputeRolloutGradient(f.task, f.world, trained, scenes, bptt, nullptr)
          ->cost;
  EXPECT_LT(after, 0.5 * before) << before << " -> " << after;
}

TEST(ControllerTrainerTest, BitIdenticalOnOneTwoAndEightThreads) {
  const Fixture f;
  const ControllerTrainingOptions o = Small(f.task);
  const ControllerTrainingResult reference = *Train(f, o, nullptr);
  ASSERT_EQ(reference.curve.size(), 4u);
  for (int threads : {1, 2, 8}) {
    ThreadPool pool(threads);
    const ControllerTrainingResult r = *Train(f, o, &pool);
    EXPECT_TRUE(r.network.weights == reference.network.weights) << threads;
    EXPECT_TRUE(r.best_network.weights == reference.best_network.weights);
    for (size_t i = 0; i < r.curve.size(); ++i) {
      EXPECT_EQ(r.curve[i].cost, reference.curve[i].cost);
      EXPECT_EQ(r.curve[i].success_rate, reference.curve[i].success_rate);
    }
  }
}

TEST(ControllerTrainerTest, ResumesBitIdenticallyFromACheckpoint) {
  const Fixture f;
  ControllerTrainingOptions o = Small(f.task);
  o.checkpoint_every = 15;
  std::map<int64_t, std::string> checkpoints;
  ControllerTrainingHooks hooks;
  hooks.checkpoint = [&](int64_t step, const std::string& bytes) {
    checkpoints[step] = bytes;
  };
  const ControllerTrainingResult whole = *Train(f, o, nullptr, hooks);
  ASSERT_EQ(checkpoints.size(), 2u);  // after steps 15 and 30
  for (int64_t step : {15, 30}) {
    ControllerTrainingHooks resume;
    resume.resume_from = checkpoints[step];
    const absl::StatusOr<ControllerTrainingResult> rest =
        Train(f, o, nullptr, resume);
    ASSERT_TRUE(rest.ok()) << rest.status();
    EXPECT_EQ(rest->steps, 40);
    EXPECT_TRUE(rest->network.weights == whole.network.weights) << step;
    EXPECT_TRUE(rest->best_network.weights == whole.best_network.weights);
    // Only the reports after the checkpoint: 20, 30, 40 or 40.
    ASSERT_FALSE(rest->curve.empty());
    EXPECT_GT(rest->curve.front().step, step);
    EXPECT_EQ(rest->curve.back().cost, whole.curve.back().cost);
  }
  // Another run's options, or corrupt bytes, are refused.
  ControllerTrainingOptions other = o;
  other.bptt.cost.lateral_weight = 2.0;
  ControllerTrainingHooks resume;
  resume.resume_from = checkpoints[15];
  EXPECT_THAT(Train(f, other, nullptr, resume).status().message(),
              HasSubstr("resume_from: checkpoint was taken with other"));
  other = o;
  other.bptt.cost.clearance_margin = 0.5;
  EXPECT_THAT(Train(f, other, nullptr, resume).status().message(),
              HasSubstr("resume_from: checkpoint was taken with other"));
  other = o;
  other.seed = 2;
  EXPECT_EQ(Train(f, other, nullptr, resume).status().code(),
            absl::StatusCode::kInvalidArgument);
  resume.resume_from[resume.resume_from.size() / 2] ^= 1;
  EXPECT_EQ(Train(f, o, nullptr, resume).status().code(),
            absl::StatusCode::kDataLoss);
}

TEST(ControllerTrainerTest, StopsOnRequestAndAtTheTimeLimit) {
  const Fixture f;
  const ControllerTrainingOptions o = Small(f.task);
  std::atomic<bool> stop{false};
  ControllerTrainingHooks hooks;
  hooks.stop = &stop;
  hooks.progress = [&](const ControllerTrainingReport&) { stop = true; };
  const ControllerTrainingResult stopped = *Train(f, o, nullptr, hooks);
  EXPECT_EQ(stopped.stop_reason, StopReason::kStopRequested);
  EXPECT_EQ(stopped.steps, 10);
  ASSERT_EQ(stopped.curve.size(), 1u);

  ControllerTrainingOptions timed = o;
  timed.max_seconds = 1e-9;
  const ControllerTrainingResult late = *Train(f, timed, nullptr);
  EXPECT_EQ(late.stop_reason, StopReason::kTimeLimit);
  EXPECT_LT(late.steps, 40);
}

// The best weights are those of the report with the highest success rate -
// collision_penalty * collision rate, the later one on ties.
TEST(ControllerTrainerTest, KeepsTheReportOfTheBestPenalisedScore) {
  const Fixture f;
  for (double penalty : {0.0, 1e-6, 1.0, 1e3}) {
    ControllerTrainingOptions o = Small(f.task);
    o.validation_scenes = 40;
    o.report_every = 5;
    o.collision_penalty = penalty;
    const ControllerTrainingResult r = *Train(f, o, nullptr);
    ASSERT_EQ(r.curve.size(), 8u);
    size_t best = 0;
    for (size_t i = 1; i < r.curve.size(); ++i) {
      auto score = [&](size_t j) {
        return r.curve[j].success_rate - penalty * r.curve[j].collision_rate;
      };
      if (score(i) >= score(best)) best = i;
    }
    EXPECT_EQ(r.best_success_rate, r.curve[best].success_rate) << penalty;
    EXPECT_EQ(r.best_collision_rate, r.curve[best].collision_rate) << penalty;
  }
}

TEST(ControllerTrainerTest, ValidationScorePenalisesCollisions) {
  EvaluationResult safe, risky;
  safe.success_rate = 0.97;
  safe.collision_rate = 0.0;
  risky.success_rate = 0.995;
  risky.collision_rate = 0.005;
  ControllerTrainingOptions o;
  // By default success decides: 0.995 - 5e-9 > 0.97.
  EXPECT_EQ(ValidationScore(o, safe), 0.97);
  EXPECT_GT(ValidationScore(o, risky), ValidationScore(o, safe));
  // At 10, one collision outweighs ten failures: 0.995 - 0.05 = 0.945.
  o.collision_penalty = 10.0;
  EXPECT_DOUBLE_EQ(ValidationScore(o, risky), 0.945);
  EXPECT_GT(ValidationScore(o, safe), ValidationScore(o, risky));
  // Equal success: fewer collisions win even under the default.
  EvaluationResult touching = safe;
  touching.collision_rate = 0.01;
  o.collision_penalty = 1e-6;
  EXPECT_GT(ValidationScore(o, safe), ValidationScore(o, touching));
}

TEST(ControllerTrainerTest, RecommendedRecipesAreValid) {
  for (const char* name : {"follow_wall", "pass"}) {
    const Task task = *NamedTask(name);
    const ControllerTrainingOptions o = RecommendedTrainingOptions(task);
    EXPECT_TRUE(ValidateControllerTrainingOptions(task, o).ok()) << name;
  }
  const ControllerTrainingOptions pass =
      RecommendedTrainingOptions(*NamedTask("pass"));
  EXPECT_EQ(pass.batch_scenes, 8);
  ASSERT_EQ(pass.stages.size(), 2u);
  EXPECT_EQ(pass.stages[1].rollout_steps, 60);
  EXPECT_EQ(pass.bptt.cost.right_wall_distance, 0.8);
  EXPECT_EQ(pass.bptt.cost.proximity_margin, 0.6);
  EXPECT_EQ(pass.bptt.cost.clearance_weight, 10.0);
  EXPECT_EQ(pass.bptt.cost.clearance_margin, 0.6);
  EXPECT_EQ(pass.validation_scenes, 1000);
  EXPECT_EQ(pass.collision_penalty, 100.0);
  // follow_wall has one vehicle: no clearance term.
  EXPECT_EQ(RecommendedTrainingOptions(*NamedTask("follow_wall"))
                .bptt.cost.clearance_weight,
            0.0);
  EXPECT_EQ(ControllerTrainingOptions().collision_penalty, 1e-6);
  EXPECT_EQ(RecommendedTrainingOptions(*NamedTask("follow_wall")).batch_scenes,
            ControllerTrainingOptions().batch_scenes);
}

TEST(ControllerTrainerTest, RejectsBadOptions) {
  const Fixture f;
  ControllerTrainingOptions o = Small(f.task);
  o.batch_scenes = 0;
  EXPECT_THAT(
      Train(f, o, nullptr).status().message(),
      HasSubstr("controller_training.batch_scenes: must be >= 1, got 0"));
  o = Small(f.task);
  o.stages = {{10, 0}};
  EXPECT_THAT(Train(f, o, nullptr).status().message(),
              HasSubstr("controller_training.stages.rollout_steps"));
  o = Small(f.task);
  o.controller.max_steer = 0.5;
  EXPECT_THAT(Train(f, o, nullptr).status().message(),
              HasSubstr("must be the task's"));
  o = Small(f.task);
  o.adam_beta2 = 1.0;
  EXPECT_THAT(Train(f, o, nullptr).status().message(),
              HasSubstr("controller_training.adam_beta2: must be in [0, 1)"));
  o = Small(f.task);
  o.collision_penalty = -1.0;
  EXPECT_THAT(Train(f, o, nullptr).status().message(),
              HasSubstr("controller_training.collision_penalty"));
}

}  // namespace
}  // namespace roboemu

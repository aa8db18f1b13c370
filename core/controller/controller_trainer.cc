#include "core/controller/controller_trainer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/checksum.h"
#include "core/base/random.h"
#include "core/base/status_macros.h"
#include "core/controller/evaluation.h"
#include "core/controller/option_checks.h"
#include "core/training/checkpoint.h"
#include "core/training/optimizer.h"

namespace roboemu {
namespace {

absl::Status Invalid(const char* field, const char* rule, double value) {
  return absl::InvalidArgumentError(absl::StrFormat(
      "controller_training.%s: %s, got %g", field, rule, value));
}

int64_t TotalSteps(const ControllerTrainingOptions& o) {
  int64_t total = 0;
  for (const ControllerStage& s : o.stages) total += s.adam_steps;
  return total;
}

// The stage of Adam step `step` (0-based).
const ControllerStage& StageOf(const ControllerTrainingOptions& o,
                               int64_t step) {
  for (const ControllerStage& s : o.stages) {
    if (step < s.adam_steps) return s;
    step -= s.adam_steps;
  }
  return o.stages.back();
}

// The generic trainer's options that stand for this run in a checkpoint
// (core/training/checkpoint.h checks each of them on resume).
TrainingOptions CheckpointIdentity(const ControllerTrainingOptions& o) {
  TrainingOptions t;
  t.algorithm = Algorithm::kAdam;
  t.precision = Precision::kDouble;
  t.hidden_units = o.controller.hidden_units;
  t.hidden_layers = o.controller.hidden_layers;
  t.training_patterns = o.batch_scenes;
  t.test_patterns = o.validation_scenes;
  t.seed = o.seed;
  t.output_init_range = o.output_init_range;
  t.adam_learning_rate = o.learning_rate;
  t.adam_beta1 = o.adam_beta1;
  t.adam_beta2 = o.adam_beta2;
  t.adam_epsilon = o.adam_epsilon;
  t.adam_decay = o.final_rate_fraction;
  t.adam_decay_cycles = static_cast<int>(TotalSteps(o));
  t.chunk_size = o.bptt.chunk_scenes;
  return t;
}

// A fingerprint of everything else that shapes the run (task, schedule,
// cost, truncation, validation), kept in TrainerState::error: an integer
// below 2^52, exact in a double.
double Fingerprint(const Task& task, const ControllerTrainingOptions& o) {
  std::string s =
      absl::StrFormat("%s %d %a %a %a", task.name, task.steps,
                      task.wall_thickness, task.target_y, task.min_progress);
  for (const TaskVehicle& v : task.vehicles) {
    absl::StrAppendFormat(&s, " %a %a %a %a %a %a %a", v.x.lo, v.x.hi, v.y.lo,
                          v.y.hi, v.heading_offset.lo, v.heading_offset.hi,
                          v.lane_heading);
  }
  for (const ControllerStage& st : o.stages) {
    absl::StrAppendFormat(&s, " %d/%d/%a", st.adam_steps, st.rollout_steps,
                          st.temperature);
  }
  const RolloutCostOptions& c = o.bptt.cost;
  absl::StrAppendFormat(
      &s, " %a %a %a %a %a %a %a %a %a %a %a", c.right_wall_distance,
      c.left_wall_distance, c.lateral_weight, c.heading_weight,
      c.smoothness_weight, c.proximity_weight, c.proximity_margin,
      c.commitment_weight, c.lateral_knee, c.proximity_knee, c.temperature);
  absl::StrAppendFormat(&s, " %a %a", c.clearance_weight, c.clearance_margin);
  absl::StrAppendFormat(&s, " %a %d %a %a %a %d", o.max_gradient_norm,
                        o.bptt.window, o.controller.straight_below,
                        o.controller.max_steer, o.controller.sensor_range,
                        o.controller.num_sensors);
  absl::StrAppendFormat(&s, " %d %a", o.validation_seed, o.collision_penalty);
  return static_cast<double>(Fnv1a64(s) >> 12);
}

NetworkWeights WithWeights(const Controller& shape, const VectorXd& weights) {
  NetworkWeights w = shape.network();
  w.weights = weights;
  return w;
}

}  // namespace

// Rates are multiples of 1 / validation_scenes >= 1e-5, so the default
// penalty only breaks ties in success.
double ValidationScore(const ControllerTrainingOptions& o,
                       const EvaluationResult& r) {
  return r.success_rate - o.collision_penalty * r.collision_rate;
}

ControllerTrainingOptions RecommendedTrainingOptions(const Task& task) {
  ControllerTrainingOptions o;
  o.controller = ControllerOptionsFor(task);
  if (task.kind == TaskKind::kPass) {
    o.batch_scenes = 8;
    o.stages = {{100, 20}, {350, 60}};
    o.final_rate_fraction = 0.3;
    RolloutCostOptions& c = o.bptt.cost;
    c.right_wall_distance = 0.8;
    c.left_wall_distance = 2.6;
    c.proximity_weight = 1.0;
    c.proximity_margin = 0.6;
    c.heading_weight = 3.0;
    c.clearance_weight = 10.0;
    c.clearance_margin = 0.6;
    o.validation_scenes = 1000;
    o.collision_penalty = 100.0;
  }
  return o;
}

absl::Status ValidateControllerTrainingOptions(
    const Task& task, const ControllerTrainingOptions& o) {
  RETURN_IF_ERROR(ValidateTask(task));
  RETURN_IF_ERROR(ValidateControllerOptions(o.controller));
  const ControllerOptions expected = ControllerOptionsFor(task);
  if (o.controller.num_sensors != expected.num_sensors ||
      o.controller.sensor_range != expected.sensor_range ||
      o.controller.max_steer != expected.max_steer) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "controller_training.controller: sensors, range and max_steer must "
        "be the task's (%d, %g, %g), got (%d, %g, %g)",
        expected.num_sensors, expected.sensor_range, expected.max_steer,
        o.controller.num_sensors, o.controller.sensor_range,
        o.controller.max_steer));
  }
  RETURN_IF_ERROR(ValidateBpttOptions(o.bptt));
  if (o.batch_scenes < 1) {
    return Invalid("batch_scenes", "must be >= 1", o.batch_scenes);
  }
  if (o.stages.empty()) {
    return absl::InvalidArgumentError(
        "controller_training.stages: must not be empty");
  }
  for (const ControllerStage& s : o.stages) {
    if (s.adam_steps < 0) {
      return Invalid("stages.adam_steps", "must be >= 0", s.adam_steps);
    }
    if (s.rollout_steps < 1) {
      return Invalid("stages.rollout_steps", "must be >= 1", s.rollout_steps);
    }
    RETURN_IF_ERROR(CheckFields("controller_training.stages",
                                {{"temperature", s.temperature}},
                                /*positive=*/false));
  }
  if (TotalSteps(o) < 1 || TotalSteps(o) > 1000000000) {
    return Invalid("stages", "must hold 1 to 1e9 Adam steps in all",
                   static_cast<double>(TotalSteps(o)));
  }
  RETURN_IF_ERROR(CheckFields("controller_training",
                              {{"learning_rate", o.learning_rate},
                               {"final_rate_fraction", o.final_rate_fraction},
                               {"adam_epsilon", o.adam_epsilon}},
                              /*positive=*/true));
  if (!(o.adam_beta1 >= 0.0 && o.adam_beta1 < 1.0)) {
    return Invalid("adam_beta1", "must be in [0, 1)", o.adam_beta1);
  }
  if (!(o.adam_beta2 >= 0.0 && o.adam_beta2 < 1.0)) {
    return Invalid("adam_beta2", "must be in [0, 1)", o.adam_beta2);
  }
  RETURN_IF_ERROR(CheckFields("controller_training",
                              {{"output_init_range", o.output_init_range},
                               {"max_gradient_norm", o.max_gradient_norm},
                               {"collision_penalty", o.collision_penalty},
                               {"max_seconds", o.max_seconds}},
                              /*positive=*/false));
  if (o.validation_scenes < 1 || o.validation_scenes > 100000) {
    return Invalid("validation_scenes", "must be in [1, 100000]",
                   o.validation_scenes);
  }
  if (o.report_every < 1) {
    return Invalid("report_every", "must be >= 1", o.report_every);
  }
  if (o.checkpoint_every < 0) {
    return Invalid("checkpoint_every", "must be >= 0",
                   static_cast<double>(o.checkpoint_every));
  }
  return absl::OkStatus();
}

absl::StatusOr<ControllerTrainingResult> TrainController(
    const Task& task, const TrainingWorld& world,
    const ControllerTrainingOptions& o, ThreadPool* pool,
    const ControllerTrainingHooks& hooks) {
  const auto start = std::chrono::steady_clock::now();
  RETURN_IF_ERROR(ValidateControllerTrainingOptions(task, o));
  const std::vector<Scene> validation =
      SampleStartScenes(task, o.validation_scenes, o.validation_seed);
  EvaluationOptions eval;
  eval.straight_below = o.controller.straight_below;
  eval.max_threads = o.bptt.max_threads;

  // Draws from Rng(seed): the initial weights, then every step's scenes.
  TrainerState state;
  state.rng.seed(o.seed);
  ASSIGN_OR_RETURN(
      Controller shape,
      Controller::CreateInitial(o.controller, o.output_init_range, state.rng));
  const int n = shape.num_parameters();
  const TrainingOptions identity = CheckpointIdentity(o);
  const double fingerprint = Fingerprint(task, o);
  state.weights = shape.network().weights;
  state.error = fingerprint;
  state.gradient = VectorXd::Zero(n);
  state.best_weights = state.weights;
  state.best_error = std::numeric_limits<double>::infinity();
  state.gd.velocity = state.rprop.step = state.rprop.previous_gradient =
      state.rprop.previous_update = VectorXd::Zero(n);
  state.adam.m = state.adam.v = VectorXd::Zero(n);
  if (!hooks.resume_from.empty()) {
    RETURN_IF_ERROR(DecodeCheckpoint(hooks.resume_from, identity,
                                     shape.num_inputs(), 1, n, &state));
    if (state.error != fingerprint) {
      return absl::InvalidArgumentError(
          "resume_from: checkpoint was taken with other task, schedule, "
          "cost or validation options");
    }
  }
  const double elapsed_before = state.elapsed_seconds;
  auto elapsed = [&] {
    return elapsed_before + std::chrono::duration<double>(
                                std::chrono::steady_clock::now() - start)
                                .count();
  };

  ControllerTrainingResult result;
  result.stop_reason = StopReason::kMaxCycles;
  const int64_t total = TotalSteps(o);
  BpttOptions bptt = o.bptt;
  double last_cost = 0.0;
  int last_k = StageOf(o, state.cycle).rollout_steps;
  // Validates the current weights, keeps the best and reports.
  auto report = [&](double rate) -> absl::Status {
    ASSIGN_OR_RETURN(
        Controller now,
        Controller::Create(o.controller, WithWeights(shape, state.weights)));
    ASSIGN_OR_RETURN(EvaluationResult v,
                     EvaluatePolicy(task, now, validation, eval, pool));
    if (-ValidationScore(o, v) <= state.best_error) {
      state.best_error = -ValidationScore(o, v);
      state.best_weights = state.weights;
    }
    ControllerTrainingReport r;
    r.step = state.cycle;
    r.rollout_steps = last_k;
    r.cost = last_cost;
    r.learning_rate = rate;
    r.success_rate = v.success_rate;
    r.collision_rate = v.collision_rate;
    r.mean_error = v.mean_error;
    r.elapsed_seconds = elapsed();
    result.curve.push_back(r);
    if (hooks.progress) hooks.progress(r);
    return absl::OkStatus();
  };
  const int64_t first_step = state.cycle;
  while (state.cycle < total) {
    if (hooks.stop != nullptr && hooks.stop->load()) {
      result.stop_reason = StopReason::kStopRequested;
      break;
    }
    if (o.max_seconds > 0.0 && elapsed() >= o.max_seconds) {
      result.stop_reason = StopReason::kTimeLimit;
      break;
    }
    const int64_t step = state.cycle;
    std::vector<Scene> batch;
    batch.reserve(o.batch_scenes);
    for (int s = 0; s < o.batch_scenes; ++s) {
      batch.push_back(SampleStartScene(task, state.rng));
    }
    const ControllerStage& stage = StageOf(o, step);
    bptt.steps = last_k = stage.rollout_steps;
    bptt.cost.temperature =
        stage.temperature > 0.0 ? stage.temperature : o.bptt.cost.temperature;
    ASSIGN_OR_RETURN(
        Controller current,
        Controller::Create(o.controller, WithWeights(shape, state.weights)));
    ASSIGN_OR_RETURN(
        RolloutGradient g,
        ComputeRolloutGradient(task, world, current, batch, bptt, pool));
    last_cost = g.cost;
    const double norm = g.gradient.norm();
    if (!std::isfinite(norm)) {
      return absl::InternalError(absl::StrFormat(
          "controller_training: non-finite gradient at step %d", step));
    }
    if (o.max_gradient_norm > 0.0 && norm > o.max_gradient_norm) {
      g.gradient *= o.max_gradient_norm / norm;
    }
    const double rate = AdamLearningRate(identity, step);
    AdamUpdate(identity, rate, g.gradient, &state.adam, state.weights);
    state.cycle = step + 1;

    if (state.cycle % o.report_every == 0 || state.cycle == total) {
      RETURN_IF_ERROR(report(rate));
    }
    if (o.checkpoint_every > 0 && state.cycle % o.checkpoint_every == 0 &&
        hooks.checkpoint) {
      state.elapsed_seconds = elapsed();
      hooks.checkpoint(
          state.cycle,
          EncodeCheckpoint(identity, shape.num_inputs(), 1, state));
    }
  }
  // A run ended early reports its last step too.
  if (state.cycle > first_step &&
      (result.curve.empty() || result.curve.back().step != state.cycle)) {
    RETURN_IF_ERROR(report(AdamLearningRate(identity, state.cycle - 1)));
  }
  result.network = WithWeights(shape, state.weights);
  result.best_network = WithWeights(shape, state.best_weights);
  ASSIGN_OR_RETURN(Controller best,
                   Controller::Create(o.controller, result.best_network));
  ASSIGN_OR_RETURN(EvaluationResult v,
                   EvaluatePolicy(task, best, validation, eval, pool));
  result.best_success_rate = v.success_rate;
  result.best_collision_rate = v.collision_rate;
  result.steps = state.cycle;
  result.elapsed_seconds = elapsed();
  return result;
}

}  // namespace roboemu

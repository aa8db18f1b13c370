// Training a controller by BPTT (core/controller/bptt.h) through a
// TrainingWorld, with Adam, on fresh batches of start scenes
// (docs/model.md §10).
//
// TrainController() is a blocking call. Each Adam step draws
// batch_scenes start scenes from the run's Rng, computes the rollout cost
// and its gradient for the current stage's K, and updates the weights.
// Every report_every steps (and after the last) it rolls a fixed
// validation set out on the analytical model with the exact mapping
// (core/controller/evaluation.h) and reports. Progress goes through a
// callback, and a stop flag is read every step. Thread-safe: concurrent
// calls share `pool` and nothing else.
#ifndef ROBOEMU_CORE_CONTROLLER_CONTROLLER_TRAINER_H_
#define ROBOEMU_CORE_CONTROLLER_CONTROLLER_TRAINER_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/controller/bptt.h"
#include "core/controller/controller.h"
#include "core/controller/evaluation.h"
#include "core/controller/task.h"
#include "core/controller/training_world.h"
#include "core/nn/network.h"
#include "core/training/trainer.h"

namespace roboemu {

class ThreadPool;

// A stretch of training with one rollout length.
struct ControllerStage {
  int adam_steps = 0;
  int rollout_steps = 0;  // K
  // The relaxation's temperature in this stage (0 = bptt.cost's).
  double temperature = 0.0;
};

struct ControllerTrainingOptions {
  // The network's shape; its sensors, range and max_steer must be the
  // task's (ControllerOptionsFor).
  ControllerOptions controller;
  // Output layer drawn uniformly from +/- this (hidden: Nguyen-Widrow);
  // small, so the first rollouts drive nearly straight.
  double output_init_range = 0.01;
  uint64_t seed = 1;
  // Fresh start scenes per Adam step.
  int batch_scenes = 16;
  // The K schedule: stages in order. Short rollouts first: a vehicle
  // cannot stray far in 20 steps, so the first stage learns to hold the
  // lane before long rollouts can drive it off into the open, where its
  // readings no longer tell it anything.
  std::vector<ControllerStage> stages = {{100, 20}, {150, 60}, {50, 100}};
  // Adam; the rate decays geometrically from learning_rate to
  // learning_rate * final_rate_fraction over all the steps. On follow_wall
  // a constant 6e-3 learned in 300 steps what 3e-3, or a decay to a third,
  // had not learned in 400.
  double learning_rate = 6e-3;
  double final_rate_fraction = 1.0;
  double adam_beta1 = 0.9;
  double adam_beta2 = 0.999;
  double adam_epsilon = 1e-8;
  // Gradients longer than this are scaled down to it (0 = never).
  double max_gradient_norm = 0.0;
  // Rollout cost, truncation, chunking and threads; `steps` is set by the
  // stage.
  BpttOptions bptt;
  // The fixed validation set, drawn from its own seed.
  int validation_scenes = 100;
  // The best weights are those of the highest validation score, success
  // rate - collision_penalty * collision rate (ties: the later report).
  // The default only breaks ties in success by fewer collisions.
  double collision_penalty = 1e-6;
  uint64_t validation_seed = 0x5eed0fca11ULL;
  // Report (and validate) every this many steps, and after the last.
  int report_every = 10;
  // Wall-clock limit in seconds (0 = none).
  double max_seconds = 0.0;
  // A checkpoint every this many steps (0 = never).
  int64_t checkpoint_every = 0;
};

// Returns the measured recipe for `task`: the defaults above for
// follow_wall. For pass: 8 scenes per step; K = 20 for 100 steps (each
// vehicle learns its own lane) then 60 for 350 (they meet near step 40),
// the rate decaying to 0.3 of its start; lanes 0.8 m from the wall on the
// right and 2.6 m on the left, 0.8 m between the vehicles' sides when they
// pass; a softer, wider proximity term (weight 1 within 0.6 m) and a
// heading weight of 3, against which a vehicle no longer learns to circle
// away from every encounter. The 0.6 m margin leaves room for the sensor
// emulator's error near the other vehicle: within 0.4 m, controllers
// trained through best_en3 touched it in about 1 % of fresh scenes. The
// readings alone still let some training seeds collide (up to 1 %), so the
// bodies' exact clearance is kept above 0.6 m too (weight 10), 0.2 m
// inside the 0.8 m the two lanes leave between the passing vehicles. The
// best weights are chosen on 1000 validation scenes, a collision counting
// as a hundred failures, since success alone favoured checkpoints that
// collide.
ControllerTrainingOptions RecommendedTrainingOptions(const Task& task);

// The validation score the best weights maximise: success rate -
// collision_penalty * collision rate.
double ValidationScore(const ControllerTrainingOptions& options,
                       const EvaluationResult& validation);

// Returns OK or InvalidArgument naming the field, e.g.
// "controller_training.batch_scenes: must be >= 1, got 0".
absl::Status ValidateControllerTrainingOptions(
    const Task& task, const ControllerTrainingOptions& options);

struct ControllerTrainingReport {
  int64_t step = 0;       // Adam steps done
  int rollout_steps = 0;  // K of the last step
  double cost = 0.0;      // batch cost before the last update
  double learning_rate = 0.0;
  // On the validation set, with the weights after the last update.
  double success_rate = 0.0;
  double collision_rate = 0.0;
  double mean_error = 0.0;
  double elapsed_seconds = 0.0;
};

struct ControllerTrainingResult {
  NetworkWeights network;       // the weights after the last step
  NetworkWeights best_network;  // the best validated weights
  // The best's validation rates (see collision_penalty).
  double best_success_rate = 0.0;
  double best_collision_rate = 0.0;
  int64_t steps = 0;
  double elapsed_seconds = 0.0;
  StopReason stop_reason = StopReason::kMaxCycles;
  std::vector<ControllerTrainingReport> curve;  // every report, in order
};

struct ControllerTrainingHooks {
  std::function<void(const ControllerTrainingReport&)>
      progress;                             // may be empty
  const std::atomic<bool>* stop = nullptr;  // may be null
  // Receives a checkpoint after step s when s % checkpoint_every == 0.
  std::function<void(int64_t step, const std::string& checkpoint)> checkpoint;
  // Non-empty: continue the run this checkpoint was taken from.
  std::string resume_from;
};

// Trains a controller for `task` through `world`; `pool` (not owned) may be
// null. Results do not depend on the number of threads. A checkpoint holds
// the weights, Adam's moments, the Rng, the step count and the best
// weights (in core/training/checkpoint.h's format); resuming from it ends
// with weights bit-identical to the uninterrupted run's, and the curve then
// holds only the later reports. A checkpoint of another run gives
// InvalidArgument "resume_from: ...", a corrupt one DataLoss. Returns
// InvalidArgument for bad options and the rollouts' errors.
absl::StatusOr<ControllerTrainingResult> TrainController(
    const Task& task, const TrainingWorld& world,
    const ControllerTrainingOptions& options, ThreadPool* pool,
    const ControllerTrainingHooks& hooks);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_CONTROLLER_TRAINER_H_

// A StartJobRequest resolved against its preset: the emulator, training
// options and encoding a job runs with.
#ifndef ROBOEMU_SERVER_RESOLVED_JOB_H_
#define ROBOEMU_SERVER_RESOLVED_JOB_H_

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "core/controller/controller_trainer.h"
#include "core/controller/task.h"
#include "core/controller/training_world.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/encoding.h"
#include "core/emulator/trained_emulator.h"
#include "core/training/trainer.h"
#include "roboemu/v1/trainer.pb.h"

namespace roboemu::server {

// The longest rollouts (task_steps and every stage's K) a controller job
// may ask for, the most scenes per batch and validation scenes: a rollout's
// tape grows with K times the scenes.
inline constexpr int kMaxControllerSteps = 1000;
inline constexpr int kMaxControllerScenes = 4096;

// The "analytical" of ControllerJob.sensors and .dynamics.
inline constexpr char kAnalyticalModel[] = "analytical";

// A controller job (StartJobRequest.controller) resolved against its task's
// recommended recipe (RecommendedTrainingOptions).
struct ResolvedControllerJob {
  Task task;
  ControllerTrainingOptions training;
  // Model ids; empty for the analytical model.
  std::string sensors_model;
  std::string dynamics_model;
};

struct ResolvedJob {
  // A controller job: `options` then carries its step count (max_cycles),
  // report_every, checkpoint_every, max_seconds, seed and shape, which the
  // job manager's limits and curve bookkeeping read; spec and encoding are
  // unused.
  std::optional<ResolvedControllerJob> controller;
  EmulatorSpec spec;
  TrainingOptions options;
  EmulatorEncoding encoding;  // options.encoding of the request
  std::string preset;         // empty without one
};

// The preset's emulator, options and encoding (if a preset is named), the
// request's emulator in place of the preset's (if given), then the set
// fields of request.options applied, every field validated and the
// encoding checked against the emulator and algorithm. InvalidArgument
// naming the field by its proto path ("options.hidden_units: ...").
absl::StatusOr<ResolvedJob> ResolveStartJobRequest(
    const v1::StartJobRequest& request);

// Looks up a stored model by id: its emulator, NotFound if unknown,
// InvalidArgument if it is no emulator (a controller).
using EmulatorLookup =
    std::function<absl::StatusOr<std::shared_ptr<const TrainedEmulator>>(
        absl::string_view id)>;

// The world a controller job trains through: its sensor and dynamics
// models from `lookup` (the analytical model for "analytical"), checked
// against the task. InvalidArgument naming controller.sensors or
// controller.dynamics for an unknown model or one of the wrong kind or
// shape.
absl::StatusOr<std::unique_ptr<const TrainingWorld>> ResolveControllerWorld(
    const ResolvedControllerJob& job, const EmulatorLookup& lookup);

// OK for a request without a controller; else ResolveStartJobRequest's
// errors, then ResolveControllerWorld's.
absl::Status CheckControllerModels(const v1::StartJobRequest& request,
                                   const EmulatorLookup& lookup);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_RESOLVED_JOB_H_

// The run of a controller job (StartJobRequest.controller): TrainController
// through the job's world, its reports, checkpoints and result in the shape
// the job manager keeps for every job.
#ifndef ROBOEMU_SERVER_CONTROLLER_TRAINING_H_
#define ROBOEMU_SERVER_CONTROLLER_TRAINING_H_

#include "absl/status/statusor.h"
#include "core/base/thread_pool.h"
#include "core/controller/controller_trainer.h"
#include "core/training/trainer.h"
#include "server/resolved_job.h"

namespace roboemu::server {

// A controller report as a curve point: cycle = Adam steps, the cost and
// validation rates in their own fields, the learning rate in both rate
// fields, the rms_pct fields 0.
CycleReport ControllerCurvePoint(const ControllerTrainingReport& report);

// Trains `job` through the world of its models (from `lookup`), with
// `hooks`' progress, stop flag, checkpoints and resume. The result's network
// is the best validated controller's, cycles its steps, the rms_pct
// figures 0.
absl::StatusOr<TrainingResult> TrainControllerJob(
    const ResolvedControllerJob& job, const EmulatorLookup& lookup,
    ThreadPool* pool, const TrainingHooks& hooks);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_CONTROLLER_TRAINING_H_

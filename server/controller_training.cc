#include "server/controller_training.h"

#include <memory>
#include <string>
#include <utility>

#include "core/base/status_macros.h"

namespace roboemu::server {

CycleReport ControllerCurvePoint(const ControllerTrainingReport& report) {
  CycleReport point;
  point.cycle = report.step;
  point.learning_rate_hidden = report.learning_rate;
  point.learning_rate_output = report.learning_rate;
  point.elapsed_seconds = report.elapsed_seconds;
  point.cost = report.cost;
  point.success_rate = report.success_rate;
  point.collision_rate = report.collision_rate;
  return point;
}

absl::StatusOr<TrainingResult> TrainControllerJob(
    const ResolvedControllerJob& job, const EmulatorLookup& lookup,
    ThreadPool* pool, const TrainingHooks& hooks) {
  ASSIGN_OR_RETURN(std::unique_ptr<const TrainingWorld> world,
                   ResolveControllerWorld(job, lookup));
  ControllerTrainingHooks controller_hooks;
  if (hooks.progress) {
    controller_hooks.progress = [&](const ControllerTrainingReport& report) {
      hooks.progress(ControllerCurvePoint(report));
    };
  }
  controller_hooks.stop = hooks.stop;
  controller_hooks.checkpoint = hooks.checkpoint;
  controller_hooks.resume_from = hooks.resume_from;
  ASSIGN_OR_RETURN(
      ControllerTrainingResult trained,
      TrainController(job.task, *world, job.training, pool, controller_hooks));
  TrainingResult result;
  result.network = std::move(trained.best_network);
  result.cycles = trained.steps;
  result.elapsed_seconds = trained.elapsed_seconds;
  result.stop_reason = trained.stop_reason;
  for (const ControllerTrainingReport& report : trained.curve) {
    result.curve.push_back(ControllerCurvePoint(report));
  }
  return result;
}

}  // namespace roboemu::server

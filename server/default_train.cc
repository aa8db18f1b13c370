// The production training function, apart so that tests of JobManager with
// a fake link without the trainer.
#include "core/emulator/emulator_training.h"
#include "server/controller_training.h"
#include "server/job_manager.h"

namespace roboemu::server {

TrainFunction DefaultTrainFunction(EmulatorLookup models) {
  return [models = std::move(models)](
             const ResolvedJob& job, ThreadPool* pool,
             const TrainingHooks& hooks) -> absl::StatusOr<TrainingResult> {
    if (job.controller.has_value()) {
      return TrainControllerJob(*job.controller, models, pool, hooks);
    }
    return TrainEmulator(job.spec, job.encoding, job.options, pool, hooks);
  };
}

}  // namespace roboemu::server

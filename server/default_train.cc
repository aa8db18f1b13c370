// The production training function, apart so that tests of JobManager with
// a fake link without the trainer.
#include "core/emulator/emulator_training.h"
#include "server/job_manager.h"

namespace roboemu::server {

TrainFunction DefaultTrainFunction() {
  return [](const ResolvedJob& job, ThreadPool* pool,
            const TrainingHooks& hooks) -> absl::StatusOr<TrainingResult> {
    return TrainEmulator(job.spec, job.encoding, job.options, pool, hooks);
  };
}

}  // namespace roboemu::server

// The production training function, apart so that tests of JobManager with
// a fake link without the trainer.
#include "core/emulator_training.h"
#include "server/job_manager.h"

namespace roboemu::server {

TrainFunction DefaultTrainFunction() {
  return [](const EmulatorSpec& spec, const TrainingOptions& options,
            ThreadPool* pool,
            const TrainingHooks& hooks) -> absl::StatusOr<TrainingResult> {
    return TrainEmulator(spec, options, pool, hooks);
  };
}

}  // namespace roboemu::server

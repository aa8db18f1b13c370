// The production training function, apart so that tests of JobManager with
// a fake link without the trainer.
#include <memory>

#include "core/patterns.h"
#include "core/status_macros.h"
#include "server/job_manager.h"

namespace roboemu::server {

TrainFunction DefaultTrainFunction() {
  return [](const EmulatorSpec& spec, const TrainingOptions& options,
            ThreadPool* pool, const ProgressCallback& progress,
            const std::atomic<bool>* stop) -> absl::StatusOr<TrainingResult> {
    ASSIGN_OR_RETURN(std::unique_ptr<EmulatorPatternSource> source,
                     EmulatorPatternSource::Create(spec));
    return Train(*source, options, pool, progress, stop);
  };
}

}  // namespace roboemu::server

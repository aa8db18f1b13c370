#include "core/base/process_tuning.h"

#include <malloc.h>

#include "absl/synchronization/mutex.h"

namespace roboemu {

void TuneProcess() {
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
}

}  // namespace roboemu

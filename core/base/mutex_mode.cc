#include "core/base/mutex_mode.h"

#include "absl/synchronization/mutex.h"

namespace roboemu {

void SkipMutexDeadlockGraph() {
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
}

}  // namespace roboemu

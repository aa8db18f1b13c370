// How the binaries run absl::Mutex.
#ifndef ROBOEMU_CORE_BASE_MUTEX_MODE_H_
#define ROBOEMU_CORE_BASE_MUTEX_MODE_H_

namespace roboemu {

// Turns off Abseil's deadlock graph for the process. Debian's Abseil is
// built without NDEBUG, which leaves the graph on and makes every Mutex
// lock several times dearer (255 against 61 ns for a nested pair). Each
// binary's main calls this first; the tests keep the graph.
void SkipMutexDeadlockGraph();

}  // namespace roboemu

#endif  // ROBOEMU_CORE_BASE_MUTEX_MODE_H_

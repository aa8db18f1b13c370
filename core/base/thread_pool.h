// A fixed-size pool of worker threads for the chunked gradients (docs/model.md
// §8).
//
// Modelled on Ceres' internal ThreadPool: Schedule() queues a task, workers
// run tasks in FIFO order, and the destructor drains the queue (every task
// already scheduled still runs) and joins the workers. Thread-safe: any
// number of threads may call Schedule() concurrently. Tasks must not block
// waiting on other tasks of the same pool; ParallelFor
// (core/base/parallel_for.h) keeps that rule by having its caller work on
// chunks too.
#ifndef ROBOEMU_CORE_BASE_THREAD_POOL_H_
#define ROBOEMU_CORE_BASE_THREAD_POOL_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"

namespace roboemu {

// How a pool's workers are scheduled.
enum class ThreadPriority {
  kNormal,      // as the thread that created the pool
  kBackground,  // SetCurrentThreadBackground() on every worker
};

// The nice increment of a background thread: at nice +10 a thread gets
// about a tenth of the CPU time a nice-0 thread wants on the same core.
inline constexpr int kBackgroundNiceIncrement = 10;

// Moves the calling thread, and it alone, to background priority so that
// normal threads (a server's RPC threads) run first when both want a core:
// the SCHED_BATCH policy (no wake-up preemption of other threads) and its
// nice value raised by kBackgroundNiceIncrement (capped at 19). Linux
// applies both per thread. An unprivileged thread cannot lower its nice
// value again, so call it only on threads that do background work to the
// end. The thread then also yields (YieldIfBackground). Returns Internal
// naming the call that failed; Unimplemented off Linux.
absl::Status SetCurrentThreadBackground();

// Whether SetCurrentThreadBackground() succeeded on the calling thread.
bool IsCurrentThreadBackground();

// sched_yield(): the core goes to any other runnable thread first.
void YieldCore();

// How often a background thread offers its core (YieldIfBackground).
inline constexpr std::chrono::microseconds kBackgroundYieldPeriod{200};

// On a background thread, at most once per kBackgroundYieldPeriod, gives
// its core to any runnable thread (YieldCore); a no-op on other threads.
// A normal thread woken on a core busy with a background thread was seen
// (perf sched) waiting up to a scheduler tick, 4 ms at 250 Hz, for the
// switch, whatever the background thread's policy; yielding between
// chunks bounds that wait by the period instead. Costs a clock read per
// call and a system call per period.
void YieldIfBackground();

// Spins until done() returns true or `limit` has passed and returns done()'s
// last value. For waits that usually end within microseconds (the next
// cycle's task, a helper's last chunk): blocking on a futex there costs more
// wake-up latency than the spin costs CPU. Pauses between polls so a
// sibling hyperthread keeps running. A background thread yields its core
// between polls too: the thread it waits for may be the one that just
// yielded to it (YieldIfBackground), and a normal thread comes first.
template <typename Done>
bool SpinUntil(Done done, std::chrono::nanoseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  const bool background = IsCurrentThreadBackground();
  while (true) {
    // Reading the clock costs ~20 ns; poll a few times between readings.
    for (int i = 0; i < 16; ++i) {
      if (done()) return true;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
    if (background) YieldCore();
    if (std::chrono::steady_clock::now() >= deadline) return done();
  }
}

class ThreadPool {
 public:
  // Starts `num_threads` workers; 0 means std::thread::hardware_concurrency()
  // (at least 1). Negative values are treated as 0. With kBackground every
  // worker lowers its own priority before it takes its first task (a
  // failure leaves it at normal priority: slower queries, same results).
  explicit ThreadPool(int num_threads,
                      ThreadPriority priority = ThreadPriority::kNormal);
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  // Runs every queued task, then joins the workers.
  ~ThreadPool();

  // Returns the number of worker threads (>= 1).
  int num_threads() const { return static_cast<int>(workers_.size()); }

  // Returns the thread-seconds spent running work for this pool so far: the
  // workers' time inside tasks plus the time callers of ParallelFor
  // (core/base/parallel_for.h) spent running chunks themselves (reported
  // through AddBusyTime). Time spent waiting for work is not counted. Divided
  // by (num_threads() x wall-clock seconds) it is the pool's utilisation; it
  // can exceed that product while several ParallelFor callers run chunks at
  // once. Cheap and thread-safe; never decreases.
  double BusySeconds() const {
    return static_cast<double>(busy_nanos_.load(std::memory_order_relaxed)) *
           1e-9;
  }

  // Adds `nanoseconds` (>= 0) of work done for the pool outside its
  // workers, e.g. by a ParallelFor caller running its share of the chunks.
  void AddBusyTime(int64_t nanoseconds) {
    busy_nanos_.fetch_add(nanoseconds, std::memory_order_relaxed);
  }

  // Queues `task` to run on some worker. Never blocks on running tasks.
  void Schedule(std::function<void()> task) ABSL_LOCKS_EXCLUDED(mu_);

  // How long an idle worker spins for a new task before it blocks: long
  // enough to bridge the serial tail of a training cycle between two
  // ParallelFor calls, short enough to be no real cost to other processes.
  static constexpr std::chrono::microseconds kIdleSpin{100};

 private:
  void WorkerLoop(ThreadPriority priority) ABSL_LOCKS_EXCLUDED(mu_);

  // Constant after construction.
  std::vector<std::thread> workers_;

  // Cumulative busy time, BusySeconds(); atomic, needs no lock.
  std::atomic<int64_t> busy_nanos_{0};
  // queue_.size(), readable without mu_ by spinning workers; changed only
  // under mu_.
  std::atomic<int> queued_{0};

  // State below is protected by mu_.
  absl::Mutex mu_;
  std::deque<std::function<void()>> queue_ ABSL_GUARDED_BY(mu_);
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_BASE_THREAD_POOL_H_

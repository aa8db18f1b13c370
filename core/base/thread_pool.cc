#include "core/base/thread_pool.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <utility>

#include "absl/strings/str_cat.h"

#if defined(__linux__)
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace roboemu {
namespace {

// The calling thread's own background state: set by
// SetCurrentThreadBackground, read only by the same thread.
struct BackgroundThreadState {
  bool background = false;
  std::chrono::steady_clock::time_point next_yield;
};

BackgroundThreadState& ThisThreadBackground() {
  thread_local BackgroundThreadState state;
  return state;
}

}  // namespace

absl::Status SetCurrentThreadBackground() {
#if defined(__linux__)
  sched_param param{};
  param.sched_priority = 0;
  // pid 0: the calling thread.
  if (sched_setscheduler(0, SCHED_BATCH, &param) != 0) {
    return absl::InternalError(absl::StrCat("sched_setscheduler(SCHED_BATCH): ",
                                            std::strerror(errno)));
  }
  // With PRIO_PROCESS a thread id names that thread alone (Linux).
  const id_t tid = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int nice = getpriority(PRIO_PROCESS, tid);
  if (errno != 0) {
    return absl::InternalError(
        absl::StrCat("getpriority: ", std::strerror(errno)));
  }
  const int target = std::min(19, nice + kBackgroundNiceIncrement);
  if (setpriority(PRIO_PROCESS, tid, target) != 0) {
    return absl::InternalError(
        absl::StrCat("setpriority(", target, "): ", std::strerror(errno)));
  }
  ThisThreadBackground().background = true;
  return absl::OkStatus();
#else
  return absl::UnimplementedError("SetCurrentThreadBackground: only on Linux");
#endif
}

bool IsCurrentThreadBackground() { return ThisThreadBackground().background; }

void YieldCore() {
#if defined(__linux__)
  sched_yield();
#else
  std::this_thread::yield();
#endif
}

void YieldIfBackground() {
  BackgroundThreadState& state = ThisThreadBackground();
  if (!state.background) return;
  const auto now = std::chrono::steady_clock::now();
  if (now < state.next_yield) return;
  state.next_yield = now + kBackgroundYieldPeriod;
  YieldCore();
}

ThreadPool::ThreadPool(int num_threads, ThreadPriority priority) {
  if (num_threads <= 0) {
    num_threads = static_cast<int>(std::thread::hardware_concurrency());
  }
  if (num_threads <= 0) num_threads = 1;
  workers_.reserve(num_threads);
  for (int i = 0; i < num_threads; ++i) {
    workers_.emplace_back([this, priority] { WorkerLoop(priority); });
  }
}

ThreadPool::~ThreadPool() {
  {
    absl::MutexLock lock(&mu_);
    stopping_ = true;
  }
  for (std::thread& worker : workers_) worker.join();
}

void ThreadPool::Schedule(std::function<void()> task) {
  absl::MutexLock lock(&mu_);
  queue_.push_back(std::move(task));
  queued_.store(static_cast<int>(queue_.size()), std::memory_order_relaxed);
}

void ThreadPool::WorkerLoop(ThreadPriority priority) {
  if (priority == ThreadPriority::kBackground) {
    // Best effort: a worker left at normal priority computes the same.
    SetCurrentThreadBackground().IgnoreError();
  }
  while (true) {
    // Spin first: a task scheduled within microseconds of the last one
    // starts without a futex wake-up.
    SpinUntil([this] { return queued_.load(std::memory_order_relaxed) > 0; },
              kIdleSpin);
    std::function<void()> task;
    {
      absl::MutexLock lock(&mu_);
      mu_.Await(absl::Condition(
          +[](ThreadPool* pool) ABSL_EXCLUSIVE_LOCKS_REQUIRED(pool->mu_) {
            return !pool->queue_.empty() || pool->stopping_;
          },
          this));
      // Drain before stopping: every scheduled task runs.
      if (queue_.empty()) return;
      task = std::move(queue_.front());
      queue_.pop_front();
      queued_.store(static_cast<int>(queue_.size()), std::memory_order_relaxed);
    }
    const auto start = std::chrono::steady_clock::now();
    task();
    AddBusyTime(std::chrono::duration_cast<std::chrono::nanoseconds>(
                    std::chrono::steady_clock::now() - start)
                    .count());
  }
}

}  // namespace roboemu

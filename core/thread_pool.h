// A fixed-size pool of worker threads for the chunked gradients (SPEC §8).
//
// Modelled on Ceres' internal ThreadPool: Schedule() queues a task, workers
// run tasks in FIFO order, and the destructor drains the queue (every task
// already scheduled still runs) and joins the workers. Thread-safe: any
// number of threads may call Schedule() concurrently. Tasks must not block
// waiting on other tasks of the same pool; ParallelFor (core/parallel_for.h)
// keeps that rule by having its caller work on chunks too.
#ifndef ROBOEMU_CORE_THREAD_POOL_H_
#define ROBOEMU_CORE_THREAD_POOL_H_

#include <deque>
#include <functional>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"

namespace roboemu {

class ThreadPool {
 public:
  // Starts `num_threads` workers; 0 means std::thread::hardware_concurrency()
  // (at least 1). Negative values are treated as 0.
  explicit ThreadPool(int num_threads);
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  // Runs every queued task, then joins the workers.
  ~ThreadPool();

  // Returns the number of worker threads (>= 1).
  int num_threads() const { return static_cast<int>(workers_.size()); }

  // Queues `task` to run on some worker. Never blocks on running tasks.
  void Schedule(std::function<void()> task) ABSL_LOCKS_EXCLUDED(mu_);

 private:
  void WorkerLoop() ABSL_LOCKS_EXCLUDED(mu_);

  // Constant after construction.
  std::vector<std::thread> workers_;

  // State below is protected by mu_.
  absl::Mutex mu_;
  std::deque<std::function<void()>> queue_ ABSL_GUARDED_BY(mu_);
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_THREAD_POOL_H_

#include "core/base/thread_pool.h"

#include <chrono>
#include <utility>

namespace roboemu {

ThreadPool::ThreadPool(int num_threads) {
  if (num_threads <= 0) {
    num_threads = static_cast<int>(std::thread::hardware_concurrency());
  }
  if (num_threads <= 0) num_threads = 1;
  workers_.reserve(num_threads);
  for (int i = 0; i < num_threads; ++i) {
    workers_.emplace_back([this] { WorkerLoop(); });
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

void ThreadPool::WorkerLoop() {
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

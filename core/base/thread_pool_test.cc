#include "core/base/thread_pool.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "absl/synchronization/blocking_counter.h"
#include "absl/synchronization/notification.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "core/base/parallel_for.h"
#include "gtest/gtest.h"

#if defined(__linux__)
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace roboemu {
namespace {

TEST(ThreadPoolTest, ZeroMeansHardwareConcurrency) {
  ThreadPool pool(0);
  EXPECT_GE(pool.num_threads(), 1);
  ThreadPool three(3);
  EXPECT_EQ(three.num_threads(), 3);
}

TEST(ThreadPoolTest, DestructorDrainsQueue) {
  std::atomic<int> ran{0};
  {
    ThreadPool pool(2);
    for (int i = 0; i < 100; ++i) pool.Schedule([&ran] { ++ran; });
  }
  EXPECT_EQ(ran.load(), 100);
}

TEST(ThreadPoolTest, ScheduleFromManyThreads) {
  std::atomic<int> ran{0};
  absl::BlockingCounter counter(400);
  ThreadPool pool(2);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 100; ++i) {
        pool.Schedule([&] {
          ++ran;
          counter.DecrementCount();
        });
      }
    });
  }
  for (auto& t : threads) t.join();
  counter.Wait();
  EXPECT_EQ(ran.load(), 400);
}

#if defined(__linux__)
struct Scheduling {
  int policy = -1;
  int nice = 0;
};

Scheduling CurrentScheduling() {
  const id_t tid = static_cast<id_t>(syscall(SYS_gettid));
  return Scheduling{sched_getscheduler(0), getpriority(PRIO_PROCESS, tid)};
}

// Returns the scheduling of both workers of a 2-thread pool: each task waits
// until the other has started, so the two run on different workers.
std::vector<Scheduling> WorkerScheduling(ThreadPriority priority) {
  ThreadPool pool(2, priority);
  std::atomic<int> started{0};
  std::vector<Scheduling> seen(2);
  absl::BlockingCounter done(2);
  for (int i = 0; i < 2; ++i) {
    pool.Schedule([&, i] {
      seen[i] = CurrentScheduling();
      ++started;
      SpinUntil([&] { return started.load() == 2; }, std::chrono::seconds(10));
      done.DecrementCount();
    });
  }
  done.Wait();
  EXPECT_EQ(started.load(), 2);
  return seen;
}

TEST(ThreadPoolPriorityTest, BackgroundWorkersUseBatchPolicyAndHigherNice) {
  const Scheduling caller = CurrentScheduling();
  for (const Scheduling& worker :
       WorkerScheduling(ThreadPriority::kBackground)) {
    EXPECT_EQ(worker.policy, SCHED_BATCH);
    EXPECT_EQ(worker.nice, std::min(19, caller.nice + 10));
  }
  // The creating thread keeps its own scheduling.
  const Scheduling after = CurrentScheduling();
  EXPECT_EQ(after.policy, caller.policy);
  EXPECT_EQ(after.nice, caller.nice);
}

TEST(ThreadPoolPriorityTest, NormalWorkersKeepTheCallersScheduling) {
  const Scheduling caller = CurrentScheduling();
  for (const Scheduling& worker : WorkerScheduling(ThreadPriority::kNormal)) {
    EXPECT_EQ(worker.policy, caller.policy);
    EXPECT_EQ(worker.nice, caller.nice);
  }
}

TEST(ThreadPoolPriorityTest, SetCurrentThreadBackgroundChangesOnlyThatThread) {
  const Scheduling caller = CurrentScheduling();
  Scheduling inside;
  absl::Status status;
  bool background_before = true;
  bool background_after = false;
  std::thread([&] {
    background_before = IsCurrentThreadBackground();
    status = SetCurrentThreadBackground();
    inside = CurrentScheduling();
    background_after = IsCurrentThreadBackground();
  }).join();
  ASSERT_TRUE(status.ok()) << status;
  // The flag YieldIfBackground reads follows the thread, not the process.
  EXPECT_FALSE(background_before);
  EXPECT_TRUE(background_after);
  EXPECT_FALSE(IsCurrentThreadBackground());
  EXPECT_EQ(inside.policy, SCHED_BATCH);
  EXPECT_EQ(inside.nice, std::min(19, caller.nice + 10));
  EXPECT_EQ(CurrentScheduling().nice, caller.nice);
  EXPECT_EQ(CurrentScheduling().policy, caller.policy);
}
#endif  // __linux__

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

TEST(ThreadPoolBusyTest, IdleWorkersAreNotBusy) {
  ThreadPool pool(2);
  absl::SleepFor(absl::Milliseconds(20));
  EXPECT_EQ(pool.BusySeconds(), 0.0);
}

TEST(ThreadPoolBusyTest, CountsAWorkersTimeInsideTasks) {
  // One worker runs tasks in FIFO order, so when `after` runs, the blocking
  // task before it has finished and its time has been added.
  absl::Notification started, release, after;
  ThreadPool pool(1);  // joined before the notifications go
  pool.Schedule([&] {
    started.Notify();
    release.WaitForNotification();
  });
  pool.Schedule([&] { after.Notify(); });
  started.WaitForNotification();
  const auto start = std::chrono::steady_clock::now();
  absl::SleepFor(absl::Milliseconds(30));
  const double blocked = SecondsSince(start);
  release.Notify();
  after.WaitForNotification();
  EXPECT_GE(pool.BusySeconds(), blocked);
}

TEST(ThreadPoolBusyTest, AddsUpAcrossWorkers) {
  absl::BlockingCounter started(2);
  absl::Notification release, both;
  std::atomic<int> arrived{0};
  ThreadPool pool(2);  // joined before the counters go
  for (int i = 0; i < 2; ++i) {
    pool.Schedule([&] {
      started.DecrementCount();
      release.WaitForNotification();
    });
  }
  started.Wait();
  const auto start = std::chrono::steady_clock::now();
  absl::SleepFor(absl::Milliseconds(30));
  const double blocked = SecondsSince(start);
  release.Notify();
  // Two tasks that wait for each other must run on different workers, and
  // each worker starts one only after its blocking task was counted.
  for (int i = 0; i < 2; ++i) {
    pool.Schedule([&] {
      if (arrived.fetch_add(1) + 1 == 2) both.Notify();
      both.WaitForNotification();
    });
  }
  both.WaitForNotification();
  // Both workers were inside a task for the whole sleep.
  EXPECT_GE(pool.BusySeconds(), 2 * blocked);
}

TEST(ThreadPoolBusyTest, CountsTheParallelForCallersShare) {
  // Both workers are blocked, so the caller runs every chunk: its time
  // must be in BusySeconds() before any task has finished.
  absl::Notification release;
  absl::BlockingCounter blocked(2);
  ThreadPool pool(2);  // joined before the notification goes
  for (int i = 0; i < 2; ++i) {
    pool.Schedule([&] {
      blocked.DecrementCount();
      release.WaitForNotification();
    });
  }
  blocked.Wait();
  double chunk_seconds = 0;  // only the caller runs chunks
  ParallelFor(&pool, 3, [&](int) {
    const auto start = std::chrono::steady_clock::now();
    absl::SleepFor(absl::Milliseconds(10));
    chunk_seconds += SecondsSince(start);
  });
  EXPECT_GE(pool.BusySeconds(), chunk_seconds);
  release.Notify();
}

TEST(ThreadPoolBusyTest, CountsAnInlineParallelFor) {
  // A single chunk runs inline on the caller, still on the pool's account.
  ThreadPool pool(2);
  double chunk_seconds = 0;
  ParallelFor(&pool, 1, [&](int) {
    const auto start = std::chrono::steady_clock::now();
    absl::SleepFor(absl::Milliseconds(10));
    chunk_seconds = SecondsSince(start);
  });
  EXPECT_GT(chunk_seconds, 0.0);
  EXPECT_GE(pool.BusySeconds(), chunk_seconds);
}

void ExpectEveryChunkOnce(ThreadPool* pool, int chunks) {
  std::vector<std::atomic<int>> counts(chunks);
  for (auto& c : counts) c = 0;
  ParallelFor(pool, chunks, [&](int i) { ++counts[i]; });
  for (int i = 0; i < chunks; ++i) EXPECT_EQ(counts[i].load(), 1) << i;
}

TEST(ParallelForTest, EveryChunkRunsExactlyOnce) {
  ExpectEveryChunkOnce(nullptr, 37);
  ThreadPool one(1);
  ExpectEveryChunkOnce(&one, 37);
  ThreadPool two(2);
  for (int chunks : {0, 1, 2, 3, 100, 1000}) ExpectEveryChunkOnce(&two, chunks);
  ThreadPool eight(8);
  ExpectEveryChunkOnce(&eight, 5);
  ExpectEveryChunkOnce(&eight, 999);
}

TEST(ParallelForTest, InlineRunsInOrderOnCaller) {
  std::vector<int> order;
  const std::thread::id caller = std::this_thread::get_id();
  bool all_on_caller = true;
  ThreadPool one(1);
  ParallelFor(&one, 5, [&](int i) {
    order.push_back(i);
    all_on_caller &= std::this_thread::get_id() == caller;
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(all_on_caller);
}

TEST(ParallelForTest, ConcurrentCallersSharingPoolBothFinish) {
  ThreadPool pool(2);
  std::atomic<int64_t> sum_a{0}, sum_b{0};
  auto job = [&pool](std::atomic<int64_t>* sum) {
    for (int rep = 0; rep < 50; ++rep) {
      ParallelFor(&pool, 64, [sum](int i) {
        volatile double x = 0;
        for (int k = 0; k < 2000; ++k) x = x + k * 1e-9;
        *sum += i;
      });
    }
  };
  std::thread a(job, &sum_a);
  std::thread b(job, &sum_b);
  a.join();
  b.join();
  EXPECT_EQ(sum_a.load(), 50 * (63 * 64 / 2));
  EXPECT_EQ(sum_b.load(), 50 * (63 * 64 / 2));
}

TEST(ParallelForTest, SlotsNeverOverlap) {
  ThreadPool pool(3);
  EXPECT_EQ(ParallelForSlots(&pool), 3);
  EXPECT_EQ(ParallelForSlots(nullptr), 1);
  std::vector<std::atomic<int>> busy(ParallelForSlots(&pool));
  for (auto& b : busy) b = 0;
  std::atomic<int> overlaps{0}, ran{0};
  ParallelForWithSlots(&pool, 500, [&](int, int slot) {
    ASSERT_GE(slot, 0);
    ASSERT_LT(slot, 3);
    if (busy[slot].fetch_add(1) != 0) ++overlaps;
    volatile double x = 0;
    for (int k = 0; k < 1000; ++k) x = x + k;
    busy[slot].fetch_sub(1);
    ++ran;
  });
  EXPECT_EQ(overlaps.load(), 0);
  EXPECT_EQ(ran.load(), 500);
}

TEST(ParallelForTest, MaxThreadsCapsAJobsShare) {
  ThreadPool pool(4);
  EXPECT_EQ(ParallelForSlots(&pool, 2), 2);
  EXPECT_EQ(ParallelForSlots(&pool, 9), 4);
  EXPECT_EQ(ParallelForSlots(&pool, 0), 4);
  std::atomic<int> running{0}, most{0}, ran{0};
  ParallelForWithSlots(
      &pool, 64,
      [&](int, int slot) {
        ASSERT_GE(slot, 0);
        ASSERT_LT(slot, 2);
        const int now = running.fetch_add(1) + 1;
        int seen = most.load();
        while (now > seen && !most.compare_exchange_weak(seen, now)) {
        }
        absl::SleepFor(absl::Microseconds(200));
        running.fetch_sub(1);
        ++ran;
      },
      2);
  EXPECT_EQ(ran.load(), 64);
  EXPECT_LE(most.load(), 2);
}

TEST(ParallelForTest, CallerProgressesWhenWorkersAreBlocked) {
  // Both workers are busy until the ParallelFor has finished: the caller
  // must run every chunk itself.
  ThreadPool pool(2);
  absl::Notification release;
  absl::BlockingCounter blocked(2);
  for (int i = 0; i < 2; ++i) {
    pool.Schedule([&] {
      blocked.DecrementCount();
      release.WaitForNotification();
    });
  }
  blocked.Wait();
  std::atomic<int> ran{0};
  ParallelFor(&pool, 10, [&](int) { ++ran; });
  EXPECT_EQ(ran.load(), 10);
  release.Notify();
}

}  // namespace
}  // namespace roboemu

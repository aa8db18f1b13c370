#include "core/base/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>

#include "absl/synchronization/mutex.h"

namespace roboemu {
namespace {

// Shared by the caller and its helper tasks; helpers that start after every
// chunk was claimed only touch this (kept alive by shared_ptr), never `fn`.
struct ParallelForState {
  explicit ParallelForState(int n) : num_chunks(n) {}
  bool AllDone() const {
    return chunks_done.load(std::memory_order_acquire) == num_chunks;
  }
  const int num_chunks;
  std::atomic<int> next_chunk{0};
  // Chunks finished. The caller spins on it, then blocks on `mu`, which
  // whoever finishes the last chunk locks and releases to wake it.
  std::atomic<int> chunks_done{0};
  absl::Mutex mu;
};

// How long the caller spins for its helpers' last chunks before blocking: a
// chunk of a training cycle takes some tens of microseconds.
constexpr std::chrono::microseconds kFinishSpin{200};

void RunChunks(ParallelForState* state, int slot,
               const std::function<void(int, int)>& fn) {
  int done = 0;
  while (true) {
    const int chunk = state->next_chunk.fetch_add(1);
    if (chunk >= state->num_chunks) break;
    fn(chunk, slot);
    ++done;
    YieldIfBackground();
  }
  if (done > 0 &&
      state->chunks_done.fetch_add(done, std::memory_order_acq_rel) + done ==
          state->num_chunks) {
    // Lets a caller blocked in Await re-evaluate AllDone().
    absl::MutexLock lock(&state->mu);
  }
}

// Adds the time since `start` to the pool's busy time (BusySeconds): the
// caller's share of the chunks is work done for the pool too.
void AddCallerBusyTime(ThreadPool* pool,
                       std::chrono::steady_clock::time_point start) {
  pool->AddBusyTime(std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::steady_clock::now() - start)
                        .count());
}

// Threads one call may keep busy, the caller included.
int Executors(ThreadPool* pool, int max_threads) {
  if (pool == nullptr) return 1;
  const int n = pool->num_threads();
  return std::max(1, max_threads > 0 ? std::min(n, max_threads) : n);
}

}  // namespace

int ParallelForSlots(ThreadPool* pool, int max_threads) {
  return Executors(pool, max_threads);
}

void ParallelFor(ThreadPool* pool, int num_chunks,
                 const std::function<void(int)>& fn, int max_threads) {
  ParallelForWithSlots(
      pool, num_chunks, [&fn](int chunk, int) { fn(chunk); }, max_threads);
}

void ParallelForWithSlots(ThreadPool* pool, int num_chunks,
                          const std::function<void(int, int)>& fn,
                          int max_threads) {
  if (num_chunks <= 0) return;
  const int executors = Executors(pool, max_threads);
  const auto start = std::chrono::steady_clock::now();
  if (executors == 1 || num_chunks == 1) {
    for (int chunk = 0; chunk < num_chunks; ++chunk) fn(chunk, 0);
    if (pool != nullptr) AddCallerBusyTime(pool, start);
    return;
  }
  auto state = std::make_shared<ParallelForState>(num_chunks);
  // The caller is one of the pool's num_threads() executors, so a job never
  // runs more than num_threads() chunks at once.
  const int helpers = std::min(executors - 1, num_chunks - 1);
  const std::function<void(int, int)>* fn_ptr = &fn;
  for (int i = 0; i < helpers; ++i) {
    pool->Schedule(
        [state, fn_ptr, i] { RunChunks(state.get(), i + 1, *fn_ptr); });
  }
  RunChunks(state.get(), 0, fn);
  AddCallerBusyTime(pool, start);
  if (SpinUntil([&state] { return state->AllDone(); }, kFinishSpin)) return;
  absl::MutexLock lock(&state->mu);
  state->mu.Await(absl::Condition(
      +[](ParallelForState* s) { return s->AllDone(); }, state.get()));
}

}  // namespace roboemu

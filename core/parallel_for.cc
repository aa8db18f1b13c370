#include "core/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <memory>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"

namespace roboemu {
namespace {

// Shared by the caller and its helper tasks; helpers that start after every
// chunk was claimed only touch this (kept alive by shared_ptr), never `fn`.
struct ParallelForState {
  explicit ParallelForState(int n) : num_chunks(n) {}
  const int num_chunks;
  std::atomic<int> next_chunk{0};
  absl::Mutex mu;
  int chunks_done ABSL_GUARDED_BY(mu) = 0;
};

void RunChunks(ParallelForState* state, int slot,
               const std::function<void(int, int)>& fn) {
  int done = 0;
  while (true) {
    const int chunk = state->next_chunk.fetch_add(1);
    if (chunk >= state->num_chunks) break;
    fn(chunk, slot);
    ++done;
  }
  if (done > 0) {
    absl::MutexLock lock(&state->mu);
    state->chunks_done += done;
  }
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
  if (executors == 1 || num_chunks == 1) {
    for (int chunk = 0; chunk < num_chunks; ++chunk) fn(chunk, 0);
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
  absl::MutexLock lock(&state->mu);
  state->mu.Await(absl::Condition(
      +[](ParallelForState* s) ABSL_EXCLUSIVE_LOCKS_REQUIRED(s->mu) {
        return s->chunks_done == s->num_chunks;
      },
      state.get()));
}

}  // namespace roboemu

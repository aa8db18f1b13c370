// ParallelFor: the one way core/ spreads work over a ThreadPool.
#ifndef ROBOEMU_CORE_BASE_PARALLEL_FOR_H_
#define ROBOEMU_CORE_BASE_PARALLEL_FOR_H_

#include <functional>

#include "core/base/thread_pool.h"

namespace roboemu {

// Runs fn(chunk) exactly once for every chunk in [0, num_chunks) and returns
// when all have finished. Runs inline, in chunk order, when `pool` is null,
// has one thread, or num_chunks <= 1. Otherwise chunks are claimed
// dynamically by the calling thread AND by up to num_threads() - 1 pool
// workers (so one call keeps at most num_threads() cores busy), so the call
// makes progress even when every worker is busy with other jobs: pool tasks
// never wait on each other, and concurrent callers sharing one pool neither
// deadlock nor starve. `fn` must be safe to call concurrently for different
// chunks; results must not depend on which thread ran a chunk.
//
// max_threads > 0 caps the executors of this call (the caller included) below
// the pool's size: a job's share of the shared pool.
void ParallelFor(ThreadPool* pool, int num_chunks,
                 const std::function<void(int)>& fn, int max_threads = 0);

// Returns how many distinct `slot` values ParallelForWithSlots(pool, ...)
// may pass: 1 when it runs inline, else the pool's num_threads() capped by
// max_threads (> 0).
int ParallelForSlots(ThreadPool* pool, int max_threads = 0);

// As ParallelFor, but calls fn(chunk, slot): calls with the same slot never
// overlap, so per-slot scratch space (cache-warm, allocated up front) is safe.
// slot is in [0, ParallelForSlots(pool)). Which chunk gets which slot varies
// from run to run: results must depend on the chunk only.
void ParallelForWithSlots(ThreadPool* pool, int num_chunks,
                          const std::function<void(int, int)>& fn,
                          int max_threads = 0);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_BASE_PARALLEL_FOR_H_

// Writes one run of a job's error curve into the JobStore: in batches, and
// no more points than the job may keep.
#ifndef ROBOEMU_SERVER_CURVE_WRITER_H_
#define ROBOEMU_SERVER_CURVE_WRITER_H_

#include <cstdint>
#include <functional>
#include <vector>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "core/training/trainer.h"
#include "server/job_store.h"
#include "server/metrics.h"

namespace roboemu::server {

// Points go to the store in one RecordProgress per batch: when
// flush_points are pending, when flush_interval has passed since the last
// flush, and on Flush(). Each flush also copies the last point's figures
// (cycles, train and test rms_pct, elapsed seconds) into the job record,
// which RecordProgress stores with the points.
// Points beyond max_points for the job are dropped (one "curve_capped" log
// line); the record's figures still follow them. Every write is fenced by
// the record's attempt (job_store.h), so a run that lost its claim writes
// nothing.
//
// Not thread-safe: the job's runner thread owns it.
class CurveWriter {
 public:
  struct Options {
    // Most points per RecordProgress; at least 1.
    int flush_points = 64;
    // Longest a point waits before it is written.
    absl::Duration flush_interval = absl::Milliseconds(100);
    // Points the job keeps in the store, those of earlier runs included.
    int64_t max_points = 100000;
    // Counts the points stored (may be null). Not owned.
    Counter* points_written = nullptr;
  };

  // `store` and `record` (the runner's copy of the job's record) are not
  // owned and must outlive the writer. `kept_points` is how many points the
  // job already has (a resumed run's, before its checkpoint). `on_flush`
  // runs after every flush that had points pending.
  CurveWriter(const Options& options, JobStore* store, JobRecord* record,
              int64_t kept_points, std::function<void()> on_flush);

  // Queues `point`, flushing when a batch is due. Returns the flush's store
  // error, OK otherwise.
  absl::Status Add(const CycleReport& point);
  // Writes the pending points, if any, and the record. Returns the store's
  // error.
  absl::Status Flush();

 private:
  // Constant after construction.
  const Options options_;
  JobStore* const store_;    // Not owned.
  JobRecord* const record_;  // Not owned.
  const std::function<void()> on_flush_;

  std::vector<CycleReport> pending_;
  absl::Time last_flush_;
  int64_t kept_points_;
  bool capped_ = false;
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_CURVE_WRITER_H_

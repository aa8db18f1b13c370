// Follows one job's stored curve by cursor, the way WatchJob does: recorded
// points first, then new ones as the runner persists them, then the job in
// its final state. Reads the store only, so a slow reader never slows the
// trainer; whichever replica trains the job, its writes wake the follower
// (JobManager::FollowOtherReplicas), and the cursor is the cycle, so every
// point comes once and in order, even across a requeued attempt that
// recomputes the cycles after its checkpoint.
#ifndef ROBOEMU_SERVER_CURVE_FOLLOWER_H_
#define ROBOEMU_SERVER_CURVE_FOLLOWER_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "core/training/trainer.h"
#include "server/job_manager.h"
#include "server/job_store.h"

namespace roboemu::server {

// One reader's cursor. Not thread-safe; the manager it reads is.
class CurveFollower {
 public:
  // What one Next() found: points in cycle order (none skipped), or, once
  // every point has been returned, the final job. Both empty when `poll`
  // passed without news.
  struct Batch {
    std::vector<CycleReport> points;
    std::optional<JobRecord> final_job;
  };

  // `manager` is not owned. Points with cycle >= from_cycle; at most `batch`
  // per Next(); Next() waits at most `poll` for news.
  CurveFollower(JobManager* manager, std::string job_id, int64_t from_cycle,
                int batch, absl::Duration poll);

  // Returns the next batch. NotFound if the job is unknown (or deleted
  // meanwhile); call no more after a batch with final_job.
  absl::StatusOr<Batch> Next();

 private:
  JobManager* const manager_;  // Not owned.
  const std::string job_id_;
  const int batch_;
  const absl::Duration poll_;
  // Bumps the manager's generation on other replicas' writes; may be null.
  const std::unique_ptr<JobStore::Subscription> subscription_;
  int64_t cursor_;
  uint64_t seen_generation_;
  // The job was terminal before the last read; an empty read then ends it.
  bool terminal_seen_ = false;
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_CURVE_FOLLOWER_H_

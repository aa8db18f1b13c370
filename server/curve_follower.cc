#include "server/curve_follower.h"

#include <utility>

#include "api/job_states.h"
#include "core/base/status_macros.h"

namespace roboemu::server {

CurveFollower::CurveFollower(JobManager* manager, std::string job_id,
                             int64_t from_cycle, int batch, absl::Duration poll)
    : manager_(manager),
      job_id_(std::move(job_id)),
      batch_(batch),
      poll_(poll),
      subscription_(manager->FollowOtherReplicas(job_id_)),
      cursor_(from_cycle),
      seen_generation_(manager->generation()) {}

absl::StatusOr<CurveFollower::Batch> CurveFollower::Next() {
  Batch batch;
  ASSIGN_OR_RETURN(batch.points, manager_->ReadCurve(job_id_, cursor_, batch_));
  if (!batch.points.empty()) {
    cursor_ = batch.points.back().cycle + 1;
    return batch;
  }
  ASSIGN_OR_RETURN(JobRecord job, manager_->Get(job_id_));
  if (terminal_seen_) {
    batch.final_job = std::move(job);
    return batch;
  }
  if (api::IsTerminal(job.state)) {
    // Points are persisted before the final state: one more read after
    // seeing it finds whatever is left.
    terminal_seen_ = true;
    return Next();
  }
  seen_generation_ = manager_->WaitForUpdate(seen_generation_, poll_);
  return batch;
}

}  // namespace roboemu::server

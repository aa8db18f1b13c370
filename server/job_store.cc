#include "server/job_store.h"

#include "absl/strings/str_cat.h"

namespace roboemu::server {

std::string NewerSchemaMessage(int stored_version, int supported_version) {
  return absl::StrCat("store schema version ", stored_version,
                      " is newer than this server's ", supported_version,
                      ": upgrade roboemu-server");
}

absl::Status CheckAttempt(absl::string_view job_id, int64_t attempt,
                          const JobRecord* current) {
  if (attempt < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("attempt: must be >= 0, got ", attempt));
  }
  if (current == nullptr) {
    return absl::NotFoundError(absl::StrCat("job ", job_id));
  }
  if (attempt == kNoAttempt || (current->state == v1::JOB_STATE_RUNNING &&
                                current->attempt == attempt)) {
    return absl::OkStatus();
  }
  return absl::FailedPreconditionError(absl::StrCat(
      "job ", job_id, ": attempt ", attempt,
      " is no longer current (the job is ", v1::JobState_Name(current->state),
      " at attempt ", current->attempt, ")"));
}

absl::Status RejectedWriteError(absl::string_view job_id, int64_t attempt,
                                const JobRecord* current) {
  absl::Status status = CheckAttempt(job_id, attempt, current);
  if (!status.ok()) return status;
  return absl::AbortedError(
      absl::StrCat("job ", job_id, " changed during the write; retry"));
}

absl::Status CheckReplicaId(absl::string_view replica_id) {
  if (!replica_id.empty()) return absl::OkStatus();
  return absl::InvalidArgumentError("replica_id: must not be empty");
}

absl::Status CheckClaimedAttempt(int64_t attempt) {
  if (attempt >= 1) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat("attempt: must be >= 1, got ", attempt));
}

absl::Status NotStoppableError(absl::string_view job_id, v1::JobState state) {
  return absl::FailedPreconditionError(
      absl::StrCat("job ", job_id, " is ", v1::JobState_Name(state),
                   "; only a QUEUED or RUNNING job can be stopped"));
}

absl::Status JobStore::RecordProgress(const JobRecord& job,
                                      absl::Span<const CycleReport> points,
                                      int64_t attempt) {
  if (!points.empty()) {
    absl::Status appended = AppendCurve(job.id, points, attempt);
    if (!appended.ok()) return appended;
  }
  return UpdateJob(job, attempt);
}

absl::StatusOr<std::vector<JobEvent>> JobStore::ListJobEvents(
    absl::string_view) {
  return absl::UnimplementedError("this store keeps no job history");
}

absl::Status JobStore::Heartbeat(absl::string_view, absl::Time, absl::Time) {
  return absl::UnimplementedError("this store keeps no replicas");
}

absl::StatusOr<std::vector<ReplicaRecord>> JobStore::ListReplicas() {
  return absl::UnimplementedError("this store keeps no replicas");
}

std::unique_ptr<JobStore::Subscription> JobStore::Subscribe(
    absl::string_view, std::function<void()>) {
  return nullptr;
}

std::string RequeueDetail(std::optional<int64_t> checkpoint_cycle) {
  if (!checkpoint_cycle) {
    return "lease expired: no checkpoint, restarts from cycle 0 with its "
           "curve reset";
  }
  return absl::StrCat("lease expired: resumes from checkpoint cycle ",
                      *checkpoint_cycle);
}

}  // namespace roboemu::server

// A JobStore in memory, for tests (the fake of google/leveldb's memenv).
#ifndef ROBOEMU_SERVER_IN_MEMORY_JOB_STORE_H_
#define ROBOEMU_SERVER_IN_MEMORY_JOB_STORE_H_

#include <map>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "server/job_store.h"

namespace roboemu::server {

// Thread-safe; nothing persists past its destruction.
class InMemoryJobStore : public JobStore {
 public:
  using JobStore::AppendCurve;
  using JobStore::FinishJob;
  using JobStore::PutCheckpoint;
  using JobStore::UpdateJob;

  absl::Status CreateJob(const JobRecord& job) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status UpdateJob(const JobRecord& job, int64_t attempt) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status FinishJob(const JobRecord& job, const ModelRecord* model,
                         int64_t attempt) override ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<JobRecord> GetJob(absl::string_view id) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<std::vector<JobRecord>> ListJobs(
      std::optional<v1::JobState> state, const ListCursor& after,
      int limit) override ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status DeleteJob(absl::string_view id) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<int> InterruptRunningJobs(absl::Time now,
                                           absl::string_view error) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status AppendCurve(absl::string_view job_id,
                           absl::Span<const CycleReport> points,
                           int64_t attempt) override ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<std::vector<CycleReport>> ReadCurve(absl::string_view job_id,
                                                     int64_t from_cycle,
                                                     int limit) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status PutCheckpoint(const CheckpointRecord& checkpoint,
                             int64_t attempt) override ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<CheckpointRecord> GetCheckpoint(
      absl::string_view job_id) override ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status ResumeJob(const JobRecord& job, int64_t after_cycle) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<std::optional<JobRecord>> ClaimNextQueuedJob(
      absl::string_view replica_id, absl::Time lease_deadline,
      absl::Time now) override ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<bool> RenewLease(absl::string_view job_id, int64_t attempt,
                                  absl::Time lease_deadline) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<int> RequeueExpiredLeases(absl::Time now) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status RequestStop(absl::string_view job_id) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<StoreStats> Stats() override ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<std::vector<JobEvent>> ListJobEvents(
      absl::string_view job_id) override ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status Heartbeat(absl::string_view replica_id, absl::Time now,
                         absl::Time forget_before) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<std::vector<ReplicaRecord>> ListReplicas() override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status PutModel(const ModelRecord& model) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<ModelRecord> GetModel(absl::string_view id) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<std::vector<ModelRecord>> ListModels(const ListCursor& after,
                                                      int limit) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status DeleteModel(absl::string_view id) override
      ABSL_LOCKS_EXCLUDED(mu_);

 private:
  // The stored job `id` if its `attempt` may write (CheckAttempt).
  absl::StatusOr<JobRecord*> FencedJob(absl::string_view id, int64_t attempt)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Drops the points of job `id` with cycle > after_cycle.
  void TrimCurve(absl::string_view id, int64_t after_cycle)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  void AddEvent(absl::string_view job_id, JobEvent event)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  absl::Mutex mu_;
  std::map<std::string, std::vector<JobEvent>, std::less<>> events_
      ABSL_GUARDED_BY(mu_);
  std::map<std::string, absl::Time, std::less<>> replicas_ ABSL_GUARDED_BY(mu_);
  std::map<std::string, JobRecord, std::less<>> jobs_ ABSL_GUARDED_BY(mu_);
  std::map<std::string, std::vector<CycleReport>, std::less<>> curves_
      ABSL_GUARDED_BY(mu_);
  std::map<std::string, ModelRecord, std::less<>> models_ ABSL_GUARDED_BY(mu_);
  std::map<std::string, CheckpointRecord, std::less<>> checkpoints_
      ABSL_GUARDED_BY(mu_);
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_IN_MEMORY_JOB_STORE_H_

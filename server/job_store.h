// The persistent state of the server: jobs, their curves and the models they
// publish. The server keeps nothing another replica would need outside a
// JobStore, so a shared store (SQLite here, PostgreSQL later) is all the
// JobManager and ModelRegistry need.
#ifndef ROBOEMU_SERVER_JOB_STORE_H_
#define ROBOEMU_SERVER_JOB_STORE_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "absl/types/span.h"
#include "core/training/trainer.h"
#include "roboemu/v1/trainer.pb.h"

namespace roboemu::server {

// One job row. Times are absl::InfinitePast() while unset.
struct JobRecord {
  std::string id;
  std::string display_name;
  // The serialized v1::StartJobRequest as submitted.
  std::string request;
  v1::JobState state = v1::JOB_STATE_QUEUED;
  absl::Time create_time = absl::InfinitePast();
  absl::Time start_time = absl::InfinitePast();
  absl::Time end_time = absl::InfinitePast();
  std::string error;
  // Result figures: the best network's once finished.
  int64_t cycles = 0;
  double train_rms_pct = 0.0;
  double test_rms_pct = 0.0;
  double elapsed_seconds = 0.0;
  v1::StopReason stop_reason = v1::STOP_REASON_UNSPECIFIED;
  std::string model_id;
  // Queue state, for replicas sharing the store. CreateJob stores it; the
  // queue calls (ClaimNextQueuedJob ... RequestStop) change it; UpdateJob
  // and FinishJob leave it as stored.
  // Times the job was claimed; 0 = never.
  int64_t attempt = 0;
  // The claimer of the current attempt and its lease, while RUNNING under a
  // claim; empty and InfinitePast once requeued or resumed.
  std::string replica_id;
  absl::Time lease_deadline = absl::InfinitePast();
  // RequestStop was called; RenewLease reports it.
  bool stop_requested = false;
};

// The `attempt` of a write that comes from no running attempt (a
// submission, an operator's change, a single-process server): it is not
// fenced.
inline constexpr int64_t kNoAttempt = 0;

// One model row.
struct ModelRecord {
  std::string id;
  std::string job_id;  // empty for an imported model
  absl::Time create_time = absl::InfinitePast();
  // The serialized v1::Model metadata.
  std::string metadata;
  // TrainedEmulator::Serialize() text.
  std::string emulator;
};

// A job's latest training checkpoint (core/training/trainer.h: an opaque,
// versioned byte string from which training resumes at cycle + 1).
struct CheckpointRecord {
  std::string job_id;
  int64_t cycle = 0;
  std::string data;
};

// One entry of a job's history, written by the store in the transaction of
// the change it records, so it shows which replica ran which attempt.
struct JobEvent {
  absl::Time time = absl::InfinitePast();
  int64_t attempt = 0;
  // The claimer, for kClaimed; empty otherwise.
  std::string replica_id;
  // kClaimed, kRequeued or kFinished.
  std::string kind;
  // kClaimed: empty; kRequeued: RequeueDetail(); kFinished: the final
  // state's name ("JOB_STATE_SUCCEEDED").
  std::string detail;
};
inline constexpr char kJobClaimed[] = "claimed";
inline constexpr char kJobRequeued[] = "requeued";
inline constexpr char kJobFinished[] = "finished";

// A server process sharing the store, as its last Heartbeat left it.
struct ReplicaRecord {
  std::string id;
  absl::Time heartbeat_time = absl::InfinitePast();
};

// Sizes of a store, for ServerStatus and the stored-jobs limit.
struct StoreStats {
  int64_t jobs = 0;
  int64_t models = 0;
  // Of `jobs`, those QUEUED and those RUNNING (every replica's).
  int64_t queued_jobs = 0;
  int64_t running_jobs = 0;
  // Bytes the store occupies: the database file and its WAL on disk (pages
  // in use for an in-memory database); the records' sizes in memory.
  int64_t bytes = 0;
};

// Position in a newest-first listing: items strictly older than this.
struct ListCursor {
  absl::Time create_time = absl::InfiniteFuture();
  std::string id;
};

// Returns true if (a_time, a_id) sorts before `cursor` in newest-first
// order, i.e. belongs on a page after it.
inline bool AfterCursor(absl::Time time, absl::string_view id,
                        const ListCursor& cursor) {
  return time < cursor.create_time ||
         (time == cursor.create_time && id < cursor.id);
}

// The message of a store whose schema version is newer than the one this
// binary supports: "store schema version 3 is newer than this server's 2:
// upgrade roboemu-server".
std::string NewerSchemaMessage(int stored_version, int supported_version);

// Returns the status of a write from `attempt` to job `job_id` whose stored
// state is `current` (null if the job does not exist), by the fence below:
// OK for kNoAttempt or while the job is RUNNING under that attempt,
// FailedPrecondition for a stale attempt, NotFound, InvalidArgument for a
// negative attempt.
absl::Status CheckAttempt(absl::string_view job_id, int64_t attempt,
                          const JobRecord* current);
// The status of a fenced write that changed nothing, given the job as read
// just after it (null if gone): as CheckAttempt, but Aborted (retry) when
// the fence would now let it through, since the job changed in between.
absl::Status RejectedWriteError(absl::string_view job_id, int64_t attempt,
                                const JobRecord* current);
// InvalidArgument for the empty replica id a claim cannot have.
absl::Status CheckReplicaId(absl::string_view replica_id);
// InvalidArgument unless `attempt` is a claimed one (>= 1), as RenewLease
// needs.
absl::Status CheckClaimedAttempt(int64_t attempt);
// The FailedPrecondition of RequestStop for a job in `state`.
absl::Status NotStoppableError(absl::string_view job_id, v1::JobState state);
// `value`, job `job_id`'s stored `what` (a JobState or a StopReason), as
// Enum; DataLoss "<store>: job <id> has <what> <value>" when `valid` knows
// no such value (a damaged row or a newer server's). `store` names the
// store as its other errors do.
template <typename Enum>
absl::StatusOr<Enum> StoredEnum(int value, bool (*valid)(int),
                                absl::string_view store,
                                absl::string_view job_id,
                                absl::string_view what) {
  if (!valid(value)) {
    return absl::DataLossError(
        absl::StrCat(store, ": job ", job_id, " has ", what, " ", value));
  }
  return static_cast<Enum>(value);
}
// The detail of a kRequeued event: "lease expired: resumes from checkpoint
// cycle 40", or without a checkpoint "lease expired: no checkpoint,
// restarts from cycle 0 with its curve reset".
std::string RequeueDetail(std::optional<int64_t> checkpoint_cycle);

// Storage of jobs, curves and models. Implementations are safe for
// concurrent use from any number of threads. Errors: NotFound for an
// unknown id, AlreadyExists for a duplicate one, DataLoss/Internal when the
// storage is corrupt or fails.
//
// Fencing: the writes a running attempt makes (UpdateJob, FinishJob,
// AppendCurve, PutCheckpoint with `attempt` >= 1) apply only while the job
// is RUNNING under that attempt, checked in the same statement as the
// write. Once its lease has been requeued or another replica has claimed
// the job, such a write changes nothing and returns FailedPrecondition.
// The overloads without `attempt` write as kNoAttempt.
class JobStore {
 public:
  virtual ~JobStore() = default;

  // Inserts a new job, queue state included.
  virtual absl::Status CreateJob(const JobRecord& job) = 0;
  // Replaces every field of an existing job but its queue state.
  absl::Status UpdateJob(const JobRecord& job) {
    return UpdateJob(job, kNoAttempt);
  }
  virtual absl::Status UpdateJob(const JobRecord& job, int64_t attempt) = 0;
  // In one transaction: updates `job`, deletes its checkpoint and, if
  // `model` is not null, inserts it.
  absl::Status FinishJob(const JobRecord& job, const ModelRecord* model) {
    return FinishJob(job, model, kNoAttempt);
  }
  virtual absl::Status FinishJob(const JobRecord& job, const ModelRecord* model,
                                 int64_t attempt) = 0;
  virtual absl::StatusOr<JobRecord> GetJob(absl::string_view id) = 0;
  // Returns at most `limit` jobs older than `after`, newest first
  // (create_time, then id, descending), only those in `state` if set.
  virtual absl::StatusOr<std::vector<JobRecord>> ListJobs(
      std::optional<v1::JobState> state, const ListCursor& after,
      int limit) = 0;
  // Deletes a job, its curve and its checkpoint.
  virtual absl::Status DeleteJob(absl::string_view id) = 0;
  // Marks every RUNNING job without a claim (replica_id empty: a
  // single-process server's) INTERRUPTED with `error` and end time `now`,
  // keeping its curve and checkpoint; returns how many. QUEUED jobs are
  // left as they are; a claimed job has a lease (RequeueExpiredLeases).
  virtual absl::StatusOr<int> InterruptRunningJobs(absl::Time now,
                                                   absl::string_view error) = 0;

  // Appends points (cycles increasing) to a job's curve in one transaction.
  absl::Status AppendCurve(absl::string_view job_id,
                           absl::Span<const CycleReport> points) {
    return AppendCurve(job_id, points, kNoAttempt);
  }
  virtual absl::Status AppendCurve(absl::string_view job_id,
                                   absl::Span<const CycleReport> points,
                                   int64_t attempt) = 0;
  // A running job's progress: appends `points` (cycles increasing, maybe
  // none) to its curve and replaces its record as UpdateJob does, both
  // fenced by `attempt`. The default is AppendCurve, then UpdateJob; a
  // store may do both in one statement (PostgresJobStore).
  virtual absl::Status RecordProgress(const JobRecord& job,
                                      absl::Span<const CycleReport> points,
                                      int64_t attempt);
  // Returns at most `limit` points with cycle >= from_cycle, in order.
  virtual absl::StatusOr<std::vector<CycleReport>> ReadCurve(
      absl::string_view job_id, int64_t from_cycle, int limit) = 0;

  // Stores `checkpoint` as its job's latest, replacing any previous one.
  // NotFound if the job is unknown.
  absl::Status PutCheckpoint(const CheckpointRecord& checkpoint) {
    return PutCheckpoint(checkpoint, kNoAttempt);
  }
  virtual absl::Status PutCheckpoint(const CheckpointRecord& checkpoint,
                                     int64_t attempt) = 0;
  // Returns the job's latest checkpoint; NotFound if it has none.
  virtual absl::StatusOr<CheckpointRecord> GetCheckpoint(
      absl::string_view job_id) = 0;
  // In one transaction: updates `job` (requeued for a resume) and deletes
  // its curve points with cycle > after_cycle, so that the resumed run's
  // points continue the curve. Clears the replica, lease and stop request
  // (the attempt count stays).
  virtual absl::Status ResumeJob(const JobRecord& job, int64_t after_cycle) = 0;

  // The queue, for replicas sharing the store: each claims jobs, holds a
  // lease on each while it runs it and renews it; a job whose lease runs
  // out goes back to the queue for another replica.
  //
  // Claims the oldest QUEUED job (create_time, then id): sets it RUNNING at
  // attempt + 1 with `replica_id`, `lease_deadline` and start time `now`,
  // and returns it; nullopt if none is queued. Concurrent claimers, in this
  // process or any other sharing the store, never get the same job.
  // InvalidArgument if `replica_id` is empty.
  virtual absl::StatusOr<std::optional<JobRecord>> ClaimNextQueuedJob(
      absl::string_view replica_id, absl::Time lease_deadline,
      absl::Time now) = 0;
  // Extends the lease of running attempt `attempt` to `lease_deadline`;
  // returns whether a stop was requested. FailedPrecondition if the job is
  // no longer RUNNING under that attempt (it must stop writing), NotFound
  // for an unknown job.
  virtual absl::StatusOr<bool> RenewLease(absl::string_view job_id,
                                          int64_t attempt,
                                          absl::Time lease_deadline) = 0;
  // In one transaction: every claimed RUNNING job whose lease_deadline is
  // before `now` goes back to QUEUED (replica and lease cleared; attempt,
  // stop request and checkpoint kept; cycles set to the checkpoint's cycle,
  // 0 without one) and its curve loses the points after the checkpoint's
  // cycle (all of them without one), so the next claimer resumes where the
  // checkpoint left off. Returns how many. A job RUNNING without a claim
  // (replica_id empty) has no lease and stays.
  virtual absl::StatusOr<int> RequeueExpiredLeases(absl::Time now) = 0;
  // Asks the job's running (or next) attempt to stop: its RenewLease
  // returns true from now on. NotFound for an unknown job,
  // FailedPrecondition if it is neither QUEUED nor RUNNING.
  virtual absl::Status RequestStop(absl::string_view job_id) = 0;

  // Counts jobs and models and measures the storage.
  virtual absl::StatusOr<StoreStats> Stats() = 0;

  // The job's history, oldest first: ClaimNextQueuedJob,
  // RequeueExpiredLeases and FinishJob from a claimed attempt each add one
  // event in their transaction. Empty for a job never claimed; NotFound
  // for an unknown job. Unimplemented for a store that keeps none.
  virtual absl::StatusOr<std::vector<JobEvent>> ListJobEvents(
      absl::string_view job_id);
  // Records that replica `replica_id` is alive at `now`, and drops the
  // records of replicas silent since `forget_before`. Unimplemented for a
  // store only one process uses.
  virtual absl::Status Heartbeat(absl::string_view replica_id, absl::Time now,
                                 absl::Time forget_before);
  // Every replica recorded, by id. Unimplemented as Heartbeat.
  virtual absl::StatusOr<std::vector<ReplicaRecord>> ListReplicas();

  // A subscription to the writes of other processes; unsubscribes when
  // destroyed.
  class Subscription {
   public:
    virtual ~Subscription() = default;
  };
  // Calls `on_change` (on a thread of the store's, briefly) after another
  // process sharing the store appended to job `job_id`'s curve or finished
  // it. Null for a store no other process writes: its writers are this
  // process's own, which tell their watchers themselves.
  virtual std::unique_ptr<Subscription> Subscribe(
      absl::string_view job_id, std::function<void()> on_change);

  virtual absl::Status PutModel(const ModelRecord& model) = 0;
  virtual absl::StatusOr<ModelRecord> GetModel(absl::string_view id) = 0;
  // As ListJobs; the records' `emulator` text may be left empty.
  virtual absl::StatusOr<std::vector<ModelRecord>> ListModels(
      const ListCursor& after, int limit) = 0;
  virtual absl::Status DeleteModel(absl::string_view id) = 0;
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_JOB_STORE_H_

// The persistent state of the server: jobs, their curves and the models they
// publish. The server keeps nothing another replica would need outside a
// JobStore, so a shared store (SQLite here, PostgreSQL later) is all the
// JobManager and ModelRegistry need.
#ifndef ROBOEMU_SERVER_JOB_STORE_H_
#define ROBOEMU_SERVER_JOB_STORE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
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
};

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

// A job's latest training checkpoint (core/training/trainer.h: an opaque, versioned
// byte string from which training resumes at cycle + 1).
struct CheckpointRecord {
  std::string job_id;
  int64_t cycle = 0;
  std::string data;
};

// Sizes of a store, for ServerStatus and the stored-jobs limit.
struct StoreStats {
  int64_t jobs = 0;
  int64_t models = 0;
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

// Storage of jobs, curves and models. Implementations are safe for
// concurrent use from any number of threads. Errors: NotFound for an
// unknown id, AlreadyExists for a duplicate one, DataLoss/Internal when the
// storage is corrupt or fails.
class JobStore {
 public:
  virtual ~JobStore() = default;

  // Inserts a new job.
  virtual absl::Status CreateJob(const JobRecord& job) = 0;
  // Replaces every field of an existing job.
  virtual absl::Status UpdateJob(const JobRecord& job) = 0;
  // In one transaction: updates `job`, deletes its checkpoint and, if
  // `model` is not null, inserts it.
  virtual absl::Status FinishJob(const JobRecord& job,
                                 const ModelRecord* model) = 0;
  virtual absl::StatusOr<JobRecord> GetJob(absl::string_view id) = 0;
  // Returns at most `limit` jobs older than `after`, newest first
  // (create_time, then id, descending), only those in `state` if set.
  virtual absl::StatusOr<std::vector<JobRecord>> ListJobs(
      std::optional<v1::JobState> state, const ListCursor& after,
      int limit) = 0;
  // Deletes a job, its curve and its checkpoint.
  virtual absl::Status DeleteJob(absl::string_view id) = 0;
  // Marks every RUNNING job INTERRUPTED with `error` and end time `now`,
  // keeping its curve and checkpoint; returns how many. QUEUED jobs are
  // left as they are.
  virtual absl::StatusOr<int> InterruptRunningJobs(absl::Time now,
                                                   absl::string_view error) = 0;

  // Appends points (cycles increasing) to a job's curve in one transaction.
  virtual absl::Status AppendCurve(absl::string_view job_id,
                                   absl::Span<const CycleReport> points) = 0;
  // Returns at most `limit` points with cycle >= from_cycle, in order.
  virtual absl::StatusOr<std::vector<CycleReport>> ReadCurve(
      absl::string_view job_id, int64_t from_cycle, int limit) = 0;

  // Stores `checkpoint` as its job's latest, replacing any previous one.
  // NotFound if the job is unknown.
  virtual absl::Status PutCheckpoint(const CheckpointRecord& checkpoint) = 0;
  // Returns the job's latest checkpoint; NotFound if it has none.
  virtual absl::StatusOr<CheckpointRecord> GetCheckpoint(
      absl::string_view job_id) = 0;
  // In one transaction: updates `job` (requeued for a resume) and deletes
  // its curve points with cycle > after_cycle, so that the resumed run's
  // points continue the curve.
  virtual absl::Status ResumeJob(const JobRecord& job, int64_t after_cycle) = 0;

  // Counts jobs and models and measures the storage.
  virtual absl::StatusOr<StoreStats> Stats() = 0;

  virtual absl::Status PutModel(const ModelRecord& model) = 0;
  virtual absl::StatusOr<ModelRecord> GetModel(absl::string_view id) = 0;
  // As ListJobs; the records' `emulator` text may be left empty.
  virtual absl::StatusOr<std::vector<ModelRecord>> ListModels(
      const ListCursor& after, int limit) = 0;
  virtual absl::Status DeleteModel(absl::string_view id) = 0;
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_JOB_STORE_H_

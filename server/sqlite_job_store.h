// A JobStore in one SQLite database file.
#ifndef ROBOEMU_SERVER_SQLITE_JOB_STORE_H_
#define ROBOEMU_SERVER_SQLITE_JOB_STORE_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "server/job_store.h"

struct sqlite3;
struct sqlite3_stmt;

namespace roboemu::server {

// Owns one sqlite3 connection, used under a mutex with prepared statements;
// WAL journal; one transaction per multi-row write. Thread-safe.
class SqliteJobStore : public JobStore {
 public:
  // Version of the schema this code reads and writes (table `meta`); Open()
  // migrates older ones.
  static constexpr int kSchemaVersion = 3;

  struct Options {
    // Database file; ":memory:" for a private in-memory database.
    std::string path = "roboemu.db";
    // How long a statement waits for another process's lock.
    int busy_timeout_ms = 5000;
  };

  // Opens (creating if needed) the database and migrates its schema to
  // kSchemaVersion: FailedPrecondition for a newer version, DataLoss if it
  // is not a roboemu database or is corrupt, Unavailable if it cannot be
  // opened.
  static absl::StatusOr<std::unique_ptr<SqliteJobStore>> Open(
      const Options& options);

  ~SqliteJobStore() override;
  SqliteJobStore(const SqliteJobStore&) = delete;
  SqliteJobStore& operator=(const SqliteJobStore&) = delete;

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
  // Bytes: the database file plus its -wal file; pages in use for
  // ":memory:".
  absl::StatusOr<StoreStats> Stats() override ABSL_LOCKS_EXCLUDED(mu_);
  // Runs PRAGMA integrity_check; OK when it answers "ok", DataLoss with its
  // first complaint otherwise.
  absl::Status CheckIntegrity() ABSL_LOCKS_EXCLUDED(mu_);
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
  // Prepared statements, indices into stmts_.
  enum Stmt {
    kBegin,
    kCommit,
    kRollback,
    kInsertJob,
    kUpdateJob,
    kGetJob,
    kListJobs,
    kListJobsByState,
    kDeleteJob,
    kDeleteCurve,
    kInterrupt,
    kJobExists,
    kInsertPoint,
    kReadCurve,
    kInsertModel,
    kGetModel,
    kListModels,
    kDeleteModel,
    kPutCheckpoint,
    kGetCheckpoint,
    kDeleteCheckpoint,
    kTruncateCurve,
    kCountJobs,
    kCountModels,
    kPageBytes,
    kJobAttempt,
    kClearLease,
    kClaim,
    kRenewLease,
    kTrimExpiredCurves,
    kRequeueExpired,
    kRequestStop,
    kCountQueued,
    kCountRunning,
    kNumStmts
  };

  // The SQL (sqlite_job_store_sql.cc): version 1 of the schema, the
  // migration from each version to the next, the statements in Stmt order.
  static const char kSchema[];
  static const char* const kMigrations[kSchemaVersion - 1];
  static const char* const kStatements[kNumStmts];

  SqliteJobStore(sqlite3* db, std::string path)
      : path_(std::move(path)), db_(db) {}
  absl::Status Init(const Options& options) ABSL_LOCKS_EXCLUDED(mu_);

  absl::Status Error(absl::string_view what) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Runs a statement that returns no rows, then resets it.
  absl::Status Step(sqlite3_stmt* stmt, absl::string_view what)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // kInsertJob, or kUpdateJob fenced by `attempt`.
  absl::Status WriteJob(Stmt which, const JobRecord& job, int64_t attempt)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // The status of a fenced write from `attempt` to job `id` that changed
  // nothing (RejectedWriteError).
  absl::Status RejectedWrite(absl::string_view id, int64_t attempt)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // The job's attempt and state; nullopt if it does not exist.
  absl::StatusOr<std::optional<JobRecord>> ReadAttempt(absl::string_view id)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Deletes the job's curve points with cycle > after_cycle.
  absl::Status TrimCurve(absl::string_view id, int64_t after_cycle)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Status InsertModel(const ModelRecord& model)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Runs `body` inside BEGIN IMMEDIATE ... COMMIT, rolling back on error.
  template <typename Fn>
  absl::Status Transaction(Fn body) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::StatusOr<std::vector<JobRecord>> ReadJobs(sqlite3_stmt* stmt)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Runs a statement that binds `id` as ?1 and returns no rows.
  absl::Status StepWithId(Stmt which, absl::string_view id,
                          absl::string_view what)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Runs a statement that returns one integer.
  absl::StatusOr<int64_t> QueryInt(Stmt which, absl::string_view what)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // The writability probe of Open(): a write transaction that changes
  // nothing, so a read-only file or a full disk fails at start-up.
  absl::Status ProbeWritable() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const std::string path_;

  absl::Mutex mu_;
  sqlite3* const db_ ABSL_PT_GUARDED_BY(mu_);
  sqlite3_stmt* stmts_[kNumStmts] ABSL_GUARDED_BY(mu_) = {};
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_SQLITE_JOB_STORE_H_

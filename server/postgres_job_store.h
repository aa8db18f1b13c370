// A JobStore in a PostgreSQL database, which any number of server
// processes may share.
#ifndef ROBOEMU_SERVER_POSTGRES_JOB_STORE_H_
#define ROBOEMU_SERVER_POSTGRES_JOB_STORE_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "server/job_store.h"
#include "server/postgres_connection.h"
#include "server/postgres_listener.h"

namespace roboemu::server {

// Owns a small pool of libpq connections; each call borrows one, runs
// prepared statements with binary parameters (one transaction per
// multi-row write) and gives it back. Thread-safe, and safe to share the
// database between processes: the schema is migrated under an advisory
// lock and every write is a single statement or a transaction.
class PostgresJobStore : public JobStore {
 public:
  // Version of the schema this code reads and writes (table `meta`).
  static constexpr int kSchemaVersion = 3;

  struct Options {
    // libpq connection URI: postgresql://user:password@host:port/database.
    std::string url;
    // Connections in the pool: how many calls run at once.
    int connections = 4;
    // How long to wait for each connection, in seconds.
    int connect_timeout_seconds = 10;
  };

  // Connects, then creates or migrates the schema (one process at a time,
  // under pg_advisory_xact_lock; the others wait for it). Unavailable if
  // the server cannot be reached or refuses the login; FailedPrecondition
  // if the database's schema is newer than kSchemaVersion; DataLoss if its
  // version row is unreadable; InvalidArgument for bad options. Messages
  // name the URL without its password.
  static absl::StatusOr<std::unique_ptr<PostgresJobStore>> Open(
      const Options& options);

  PostgresJobStore(const PostgresJobStore&) = delete;
  PostgresJobStore& operator=(const PostgresJobStore&) = delete;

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
  // One statement, committed without waiting for the WAL flush (see
  // kRecordProgress in postgres_job_store_sql.cc).
  absl::Status RecordProgress(const JobRecord& job,
                              absl::Span<const CycleReport> points,
                              int64_t attempt) override
      ABSL_LOCKS_EXCLUDED(mu_);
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
  // SELECT ... FOR UPDATE SKIP LOCKED: replicas never wait for each other
  // (a queued job another transaction is writing that instant is left for
  // the next claim).
  absl::StatusOr<std::optional<JobRecord>> ClaimNextQueuedJob(
      absl::string_view replica_id, absl::Time lease_deadline,
      absl::Time now) override ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<bool> RenewLease(absl::string_view job_id, int64_t attempt,
                                  absl::Time lease_deadline) override
      ABSL_LOCKS_EXCLUDED(mu_);
  // Skips the jobs another transaction is writing (the next call takes
  // them).
  absl::StatusOr<int> RequeueExpiredLeases(absl::Time now) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status RequestStop(absl::string_view job_id) override
      ABSL_LOCKS_EXCLUDED(mu_);
  // Bytes: pg_total_relation_size (heap, indexes, TOAST) of its tables.
  absl::StatusOr<StoreStats> Stats() override ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status PutModel(const ModelRecord& model) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<ModelRecord> GetModel(absl::string_view id) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<std::vector<ModelRecord>> ListModels(const ListCursor& after,
                                                      int limit) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status DeleteModel(absl::string_view id) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<std::vector<JobEvent>> ListJobEvents(
      absl::string_view job_id) override ABSL_LOCKS_EXCLUDED(mu_);
  absl::Status Heartbeat(absl::string_view replica_id, absl::Time now,
                         absl::Time forget_before) override
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<std::vector<ReplicaRecord>> ListReplicas() override
      ABSL_LOCKS_EXCLUDED(mu_);
  // LISTEN on the job's channel: AppendCurve, RecordProgress and FinishJob
  // NOTIFY it in their transaction.
  std::unique_ptr<Subscription> Subscribe(
      absl::string_view job_id, std::function<void()> on_change) override;

 private:
  class Borrowed;

  PostgresJobStore(std::vector<std::unique_ptr<PgConnection>> connections,
                   std::unique_ptr<PgListener> listener);
  // Creates or migrates the schema on `connection`.
  static absl::Status Migrate(PgConnection& connection);

  // Waits for an idle connection and takes it.
  PgConnection* Take() ABSL_LOCKS_EXCLUDED(mu_);
  void GiveBack(PgConnection* connection) ABSL_LOCKS_EXCLUDED(mu_);

  // Constant after construction: every connection, idle or lent.
  const std::vector<std::unique_ptr<PgConnection>> connections_;
  const std::unique_ptr<PgListener> listener_;

  absl::Mutex mu_;
  // Not owned (connections_ owns them). A lent connection is used by its
  // borrower alone.
  std::vector<PgConnection*> idle_ ABSL_GUARDED_BY(mu_);
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_POSTGRES_JOB_STORE_H_

#include "server/postgres_job_store.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "core/base/status_macros.h"
#include "server/postgres_job_store_sql.h"

namespace roboemu::server {
namespace {

namespace sql = postgres_sql;

absl::StatusOr<PgResult> Run(PgConnection& connection, sql::Stmt which,
                             const PgParams& params, absl::string_view what) {
  return connection.Execute(which, sql::kStatements[which], params, what);
}

// Binds the job columns but the queue state, in table order.
PgParams JobParams(const JobRecord& job) {
  PgParams params;
  params.Text(job.id)
      .Text(job.display_name)
      .Bytes(job.request)
      .Int32(job.state)
      .Time(job.create_time)
      .Time(job.start_time)
      .Time(job.end_time)
      .Text(job.error)
      .Int64(job.cycles)
      .Double(job.train_rms_pct)
      .Double(job.test_rms_pct)
      .Double(job.elapsed_seconds)
      .Int32(job.stop_reason)
      .Text(job.model_id);
  return params;
}

// Binds the points as the 11 arrays ROBOEMU_INSERT_POINTS unnests.
void PointArrays(absl::Span<const CycleReport> points, PgParams& params) {
  std::vector<int64_t> cycles;
  std::vector<double> train, test, rate_hidden, rate_output, elapsed, cost,
      success, collision;
  std::vector<bool> noise, reversed;
  for (const CycleReport& point : points) {
    cycles.push_back(point.cycle);
    train.push_back(point.train_rms_pct);
    test.push_back(point.test_rms_pct);
    rate_hidden.push_back(point.learning_rate_hidden);
    rate_output.push_back(point.learning_rate_output);
    elapsed.push_back(point.elapsed_seconds);
    noise.push_back(point.noise_applied);
    reversed.push_back(point.step_reversed);
    cost.push_back(point.cost);
    success.push_back(point.success_rate);
    collision.push_back(point.collision_rate);
  }
  params.Int64Array(cycles)
      .DoubleArray(train)
      .DoubleArray(test)
      .DoubleArray(rate_hidden)
      .DoubleArray(rate_output)
      .DoubleArray(elapsed)
      .BoolArray(noise)
      .BoolArray(reversed)
      .DoubleArray(cost)
      .DoubleArray(success)
      .DoubleArray(collision);
}

// JobParams, then the fence of a write from `attempt` and the job's NOTIFY
// channel ($15..$17 of ROBOEMU_UPDATE_JOB's statements).
PgParams FencedJobParams(const JobRecord& job, int64_t attempt) {
  PgParams params = JobParams(job);
  params.Int64(attempt)
      .Int32(v1::JOB_STATE_RUNNING)
      .Text(sql::JobChannel(job.id));
  return params;
}

absl::StatusOr<std::vector<JobRecord>> ReadJobs(const PgConnection& connection,
                                                const PgResult& result) {
  std::vector<JobRecord> jobs;
  // For the errors of StoredEnum, as connection.Error would name the store.
  const std::string store = connection.label();
  for (int row = 0; row < result.rows(); ++row) {
    JobRecord job;
    job.id = result.Bytes(row, 0);
    job.display_name = result.Bytes(row, 1);
    job.request = result.Bytes(row, 2);
    ASSIGN_OR_RETURN(job.state, StoredEnum<v1::JobState>(
                                    result.Int32(row, 3), v1::JobState_IsValid,
                                    store, job.id, "state"));
    job.create_time = result.Time(row, 4);
    job.start_time = result.Time(row, 5);
    job.end_time = result.Time(row, 6);
    job.error = result.Bytes(row, 7);
    job.cycles = result.Int64(row, 8);
    job.train_rms_pct = result.Double(row, 9);
    job.test_rms_pct = result.Double(row, 10);
    job.elapsed_seconds = result.Double(row, 11);
    ASSIGN_OR_RETURN(job.stop_reason,
                     StoredEnum<v1::StopReason>(result.Int32(row, 12),
                                                v1::StopReason_IsValid, store,
                                                job.id, "stop reason"));
    job.model_id = result.Bytes(row, 13);
    job.attempt = result.Int64(row, 14);
    job.replica_id = result.Bytes(row, 15);
    job.lease_deadline = result.Time(row, 16);
    job.stop_requested = result.Bool(row, 17);
    jobs.push_back(std::move(job));
  }
  return jobs;
}

ModelRecord ReadModel(const PgResult& result, int row) {
  ModelRecord model;
  model.id = result.Bytes(row, 0);
  model.job_id = result.Bytes(row, 1);
  model.create_time = result.Time(row, 2);
  model.metadata = result.Bytes(row, 3);
  model.emulator = result.Bytes(row, 4);
  return model;
}

// The job's attempt and state; nullopt if it does not exist.
absl::StatusOr<std::optional<JobRecord>> ReadAttempt(PgConnection& connection,
                                                     absl::string_view id) {
  ASSIGN_OR_RETURN(PgResult result,
                   Run(connection, sql::kJobAttempt, PgParams().Text(id),
                       "reading a job's attempt"));
  if (result.rows() == 0) return std::nullopt;
  JobRecord job;
  job.attempt = result.Int64(0, 0);
  job.state = static_cast<v1::JobState>(result.Int32(0, 1));
  return job;
}

// NotFound unless job `id` exists: tells an empty listing of a job's rows
// from an unknown job.
absl::Status RequireJob(PgConnection& connection, absl::string_view id) {
  ASSIGN_OR_RETURN(std::optional<JobRecord> job, ReadAttempt(connection, id));
  if (!job) return absl::NotFoundError(absl::StrCat("job ", id));
  return absl::OkStatus();
}

// The status of a fenced write from `attempt` to job `id` that changed
// nothing (RejectedWriteError).
absl::Status RejectedWrite(PgConnection& connection, absl::string_view id,
                           int64_t attempt) {
  ASSIGN_OR_RETURN(std::optional<JobRecord> current,
                   ReadAttempt(connection, id));
  return RejectedWriteError(id, attempt, current ? &*current : nullptr);
}

// Runs a fenced write to job `job_id` whose first column counts the job
// rows it wrote: the rejection's status if none.
absl::Status FencedWrite(PgConnection& connection, sql::Stmt which,
                         const PgParams& params, absl::string_view job_id,
                         int64_t attempt, absl::string_view what) {
  ASSIGN_OR_RETURN(PgResult result, Run(connection, which, params, what));
  if (result.Int64(0, 0) > 0) return absl::OkStatus();
  return RejectedWrite(connection, job_id, attempt);
}

absl::Status UpdateJobRow(PgConnection& connection, const JobRecord& job,
                          int64_t attempt) {
  PgParams params = JobParams(job);
  params.Int64(attempt).Int32(v1::JOB_STATE_RUNNING);
  ASSIGN_OR_RETURN(PgResult result, Run(connection, sql::kUpdateJob, params,
                                        absl::StrCat("writing job ", job.id)));
  if (result.affected() == 0) return RejectedWrite(connection, job.id, attempt);
  return absl::OkStatus();
}

absl::Status InsertModel(PgConnection& connection, const ModelRecord& model) {
  PgParams params;
  params.Text(model.id)
      .Text(model.job_id)
      .Time(model.create_time)
      .Bytes(model.metadata)
      .Text(model.emulator);
  return Run(connection, sql::kInsertModel, params,
             absl::StrCat("writing model ", model.id))
      .status();
}

// Runs a statement that deletes the row of `id`; NotFound (naming `what`
// and `id`) if there was none.
absl::Status DeleteRow(PgConnection& connection, sql::Stmt which,
                       absl::string_view what, absl::string_view id) {
  ASSIGN_OR_RETURN(PgResult result,
                   Run(connection, which, PgParams().Text(id),
                       absl::StrCat("deleting ", what, " ", id)));
  if (result.affected() == 0) {
    return absl::NotFoundError(absl::StrCat(what, " ", id));
  }
  return absl::OkStatus();
}

}  // namespace

// A connection taken from the pool for one call.
class PostgresJobStore::Borrowed {
 public:
  explicit Borrowed(PostgresJobStore* store)
      : store_(store), connection_(store->Take()) {}
  ~Borrowed() { store_->GiveBack(connection_); }
  Borrowed(const Borrowed&) = delete;
  Borrowed& operator=(const Borrowed&) = delete;

  PgConnection& operator*() const { return *connection_; }

 private:
  PostgresJobStore* const store_;
  PgConnection* const connection_;
};

absl::StatusOr<std::unique_ptr<PostgresJobStore>> PostgresJobStore::Open(
    const Options& options) {
  const std::string name = RedactPostgresUrl(options.url);
  if (!IsPostgresUrl(options.url)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "options.url: must start with postgresql:// or postgres://, got \"",
        name, "\""));
  }
  if (options.connections < 1 || options.connections > 64) {
    return absl::InvalidArgumentError(absl::StrCat(
        "options.connections: must be in [1, 64], got ", options.connections));
  }
  std::vector<std::unique_ptr<PgConnection>> connections;
  for (int i = 0; i < options.connections; ++i) {
    ASSIGN_OR_RETURN(std::unique_ptr<PgConnection> connection,
                     PgConnection::Connect(options.url, name,
                                           options.connect_timeout_seconds));
    if (i == 0) RETURN_IF_ERROR(Migrate(*connection));
    connections.push_back(std::move(connection));
  }
  ASSIGN_OR_RETURN(std::unique_ptr<PgConnection> listening,
                   PgConnection::Connect(options.url, name,
                                         options.connect_timeout_seconds));
  return std::unique_ptr<PostgresJobStore>(
      new PostgresJobStore(std::move(connections),
                           std::make_unique<PgListener>(std::move(listening))));
}

PostgresJobStore::PostgresJobStore(
    std::vector<std::unique_ptr<PgConnection>> connections,
    std::unique_ptr<PgListener> listener)
    : connections_(std::move(connections)), listener_(std::move(listener)) {
  absl::MutexLock lock(&mu_);
  for (const auto& connection : connections_) idle_.push_back(connection.get());
}

absl::Status PostgresJobStore::Migrate(PgConnection& connection) {
  return connection.Transaction([&]() -> absl::Status {
    // Released at COMMIT or ROLLBACK; a second process blocks here until
    // the first has finished migrating.
    RETURN_IF_ERROR(Run(connection, sql::kLock,
                        PgParams().Int64(sql::kMigrationLock),
                        "locking the schema")
                        .status());
    RETURN_IF_ERROR(connection.Exec(sql::kMetaTable, "creating table meta"));
    ASSIGN_OR_RETURN(PgResult result,
                     Run(connection, sql::kReadVersion, PgParams(),
                         "reading the schema version"));
    int version = 0;
    if (result.rows() > 0) {
      const std::string text = result.Bytes(0, 0);
      if (!absl::SimpleAtoi(text, &version) || version < 1) {
        return connection.Error(
            absl::StatusCode::kDataLoss,
            absl::StrCat("meta.schema_version: must be a positive integer, "
                         "got \"",
                         text, "\""));
      }
    }
    if (version > kSchemaVersion) {
      return connection.Error(absl::StatusCode::kFailedPrecondition,
                              NewerSchemaMessage(version, kSchemaVersion));
    }
    for (int from = version; from < kSchemaVersion; ++from) {
      RETURN_IF_ERROR(connection.Exec(
          sql::kMigrations[from],
          absl::StrCat("migrating the schema to version ", from + 1)));
    }
    if (version == kSchemaVersion) return absl::OkStatus();
    return Run(connection, sql::kWriteVersion,
               PgParams().Text(absl::StrCat(kSchemaVersion)),
               "writing the schema version")
        .status();
  });
}

PgConnection* PostgresJobStore::Take() {
  absl::MutexLock lock(&mu_);
  mu_.Await(absl::Condition(
      +[](std::vector<PgConnection*>* idle) { return !idle->empty(); },
      &idle_));
  PgConnection* connection = idle_.back();
  idle_.pop_back();
  return connection;
}

void PostgresJobStore::GiveBack(PgConnection* connection) {
  absl::MutexLock lock(&mu_);
  idle_.push_back(connection);
}

absl::Status PostgresJobStore::CreateJob(const JobRecord& job) {
  PgParams params = JobParams(job);
  params.Int64(job.attempt)
      .Text(job.replica_id)
      .Time(job.lease_deadline)
      .Bool(job.stop_requested);
  Borrowed connection(this);
  return Run(*connection, sql::kInsertJob, params,
             absl::StrCat("writing job ", job.id))
      .status();
}

absl::Status PostgresJobStore::UpdateJob(const JobRecord& job,
                                         int64_t attempt) {
  Borrowed connection(this);
  return UpdateJobRow(*connection, job, attempt);
}

absl::Status PostgresJobStore::FinishJob(const JobRecord& job,
                                         const ModelRecord* model,
                                         int64_t attempt) {
  const ModelRecord none;
  const ModelRecord& published = model != nullptr ? *model : none;
  PgParams params = FencedJobParams(job, attempt);
  params.Bool(model != nullptr)
      .Text(published.id)
      .Text(published.job_id)
      .Time(published.create_time)
      .Bytes(published.metadata)
      .Text(published.emulator)
      .Time(absl::Now())
      .Text(kJobFinished)
      .Text(v1::JobState_Name(job.state));
  Borrowed connection(this);
  return FencedWrite(*connection, sql::kFinishJob, params, job.id, attempt,
                     absl::StrCat("finishing job ", job.id));
}

absl::StatusOr<JobRecord> PostgresJobStore::GetJob(absl::string_view id) {
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result, Run(*connection, sql::kGetJob,
                                        PgParams().Text(id), "reading job"));
  ASSIGN_OR_RETURN(std::vector<JobRecord> jobs, ReadJobs(*connection, result));
  if (jobs.empty()) return absl::NotFoundError(absl::StrCat("job ", id));
  return std::move(jobs.front());
}

absl::StatusOr<std::vector<JobRecord>> PostgresJobStore::ListJobs(
    std::optional<v1::JobState> state, const ListCursor& after, int limit) {
  PgParams params;
  params.Time(after.create_time)
      .Text(after.id)
      .Int64(limit)
      .Bool(state.has_value())
      .Int32(state.value_or(v1::JOB_STATE_UNSPECIFIED));
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result,
                   Run(*connection, sql::kListJobs, params, "listing jobs"));
  return ReadJobs(*connection, result);
}

absl::Status PostgresJobStore::DeleteJob(absl::string_view id) {
  Borrowed connection(this);
  PgConnection& c = *connection;
  return c.Transaction([&]() -> absl::Status {
    RETURN_IF_ERROR(DeleteRow(c, sql::kDeleteJob, "job", id));
    return Run(c, sql::kDeleteCurve, PgParams().Text(id), "deleting a curve")
        .status();
  });
}

absl::StatusOr<int> PostgresJobStore::InterruptRunningJobs(
    absl::Time now, absl::string_view error) {
  PgParams params;
  params.Int32(v1::JOB_STATE_INTERRUPTED)
      .Time(now)
      .Text(error)
      .Int32(v1::JOB_STATE_RUNNING);
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result, Run(*connection, sql::kInterrupt, params,
                                        "interrupting jobs"));
  return static_cast<int>(result.affected());
}

absl::Status PostgresJobStore::AppendCurve(absl::string_view job_id,
                                           absl::Span<const CycleReport> points,
                                           int64_t attempt) {
  // One statement for all the points: one round trip, one transaction.
  PgParams params;
  params.Text(job_id)
      .Int64(attempt)
      .Int32(v1::JOB_STATE_RUNNING)
      .Text(sql::JobChannel(job_id));
  PointArrays(points, params);
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result,
                   Run(*connection, sql::kAppendCurve, params,
                       absl::StrCat("appending to the curve of ", job_id)));
  if (result.Int64(0, 0) > 0) return absl::OkStatus();
  absl::Status rejected = RejectedWrite(*connection, job_id, attempt);
  // No points inserts nothing, and is no rejection.
  if (points.empty() && absl::IsAborted(rejected)) return absl::OkStatus();
  return rejected;
}

absl::Status PostgresJobStore::RecordProgress(
    const JobRecord& job, absl::Span<const CycleReport> points,
    int64_t attempt) {
  PgParams params = FencedJobParams(job, attempt);
  PointArrays(points, params);
  Borrowed connection(this);
  return FencedWrite(*connection, sql::kRecordProgress, params, job.id, attempt,
                     absl::StrCat("recording the progress of ", job.id));
}

absl::StatusOr<std::vector<CycleReport>> PostgresJobStore::ReadCurve(
    absl::string_view job_id, int64_t from_cycle, int limit) {
  PgParams params;
  params.Text(job_id).Int64(from_cycle).Int64(limit);
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result, Run(*connection, sql::kReadCurve, params,
                                        "reading a curve"));
  if (result.rows() == 0) RETURN_IF_ERROR(RequireJob(*connection, job_id));
  std::vector<CycleReport> points;
  for (int row = 0; row < result.rows(); ++row) {
    CycleReport point;
    point.cycle = result.Int64(row, 0);
    point.train_rms_pct = result.Double(row, 1);
    point.test_rms_pct = result.Double(row, 2);
    point.learning_rate_hidden = result.Double(row, 3);
    point.learning_rate_output = result.Double(row, 4);
    point.elapsed_seconds = result.Double(row, 5);
    point.noise_applied = result.Bool(row, 6);
    point.step_reversed = result.Bool(row, 7);
    point.cost = result.Double(row, 8);
    point.success_rate = result.Double(row, 9);
    point.collision_rate = result.Double(row, 10);
    points.push_back(point);
  }
  return points;
}

absl::Status PostgresJobStore::PutCheckpoint(const CheckpointRecord& checkpoint,
                                             int64_t attempt) {
  PgParams params;
  params.Text(checkpoint.job_id)
      .Int64(checkpoint.cycle)
      .Bytes(checkpoint.data)
      .Int64(attempt)
      .Int32(v1::JOB_STATE_RUNNING);
  Borrowed connection(this);
  ASSIGN_OR_RETURN(
      PgResult result,
      Run(*connection, sql::kPutCheckpoint, params,
          absl::StrCat("writing the checkpoint of ", checkpoint.job_id)));
  if (result.affected() > 0) return absl::OkStatus();
  return RejectedWrite(*connection, checkpoint.job_id, attempt);
}

absl::StatusOr<CheckpointRecord> PostgresJobStore::GetCheckpoint(
    absl::string_view job_id) {
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result,
                   Run(*connection, sql::kGetCheckpoint,
                       PgParams().Text(job_id), "reading a checkpoint"));
  if (result.rows() == 0) {
    return absl::NotFoundError(absl::StrCat("checkpoint of job ", job_id));
  }
  CheckpointRecord checkpoint;
  checkpoint.job_id = std::string(job_id);
  checkpoint.cycle = result.Int64(0, 0);
  checkpoint.data = result.Bytes(0, 1);
  return checkpoint;
}

absl::Status PostgresJobStore::ResumeJob(const JobRecord& job,
                                         int64_t after_cycle) {
  Borrowed connection(this);
  PgConnection& c = *connection;
  return c.Transaction([&]() -> absl::Status {
    RETURN_IF_ERROR(UpdateJobRow(c, job, kNoAttempt));
    RETURN_IF_ERROR(
        Run(c, sql::kClearLease, PgParams().Text(job.id), "clearing a lease")
            .status());
    return Run(c, sql::kTruncateCurve,
               PgParams().Text(job.id).Int64(after_cycle), "trimming a curve")
        .status();
  });
}

absl::StatusOr<std::optional<JobRecord>> PostgresJobStore::ClaimNextQueuedJob(
    absl::string_view replica_id, absl::Time lease_deadline, absl::Time now) {
  RETURN_IF_ERROR(CheckReplicaId(replica_id));
  PgParams params;
  params.Int32(v1::JOB_STATE_RUNNING)
      .Text(replica_id)
      .Time(lease_deadline)
      .Time(now)
      .Int32(v1::JOB_STATE_QUEUED)
      .Text(kJobClaimed);
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result,
                   Run(*connection, sql::kClaim, params, "claiming a job"));
  ASSIGN_OR_RETURN(std::vector<JobRecord> claimed,
                   ReadJobs(*connection, result));
  if (claimed.empty()) return std::nullopt;
  return std::move(claimed.front());
}

absl::StatusOr<bool> PostgresJobStore::RenewLease(absl::string_view job_id,
                                                  int64_t attempt,
                                                  absl::Time lease_deadline) {
  RETURN_IF_ERROR(CheckClaimedAttempt(attempt));
  PgParams params;
  params.Text(job_id)
      .Int64(attempt)
      .Time(lease_deadline)
      .Int32(v1::JOB_STATE_RUNNING);
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result, Run(*connection, sql::kRenewLease, params,
                                        "renewing a lease"));
  if (result.rows() > 0) return result.Bool(0, 0);
  return RejectedWrite(*connection, job_id, attempt);
}

absl::StatusOr<int> PostgresJobStore::RequeueExpiredLeases(absl::Time now) {
  Borrowed connection(this);
  PgConnection& c = *connection;
  int count = 0;
  RETURN_IF_ERROR(c.Transaction([&]() -> absl::Status {
    // Locked until COMMIT, so the trim and the requeue see the same jobs.
    ASSIGN_OR_RETURN(PgResult expired,
                     Run(c, sql::kLockExpired,
                         PgParams().Int32(v1::JOB_STATE_RUNNING).Time(now),
                         "finding expired leases"));
    std::vector<std::string> ids, details;
    for (int row = 0; row < expired.rows(); ++row) {
      ids.push_back(expired.Bytes(row, 0));
      details.push_back(
          RequeueDetail(expired.IsNull(row, 1)
                            ? std::nullopt
                            : std::optional<int64_t>(expired.Int64(row, 1))));
    }
    count = static_cast<int>(ids.size());
    if (ids.empty()) return absl::OkStatus();
    // One history event per job, at its current attempt.
    PgParams events;
    events.TextArray(ids).Time(now).Text(kJobRequeued).TextArray(details);
    RETURN_IF_ERROR(
        Run(c, sql::kInsertEvents, events, "writing job history").status());
    RETURN_IF_ERROR(Run(c, sql::kTrimExpiredCurves, PgParams().TextArray(ids),
                        "trimming curves")
                        .status());
    return Run(c, sql::kRequeueExpired,
               PgParams().TextArray(ids).Int32(v1::JOB_STATE_QUEUED),
               "requeueing jobs")
        .status();
  }));
  return count;
}

absl::Status PostgresJobStore::RequestStop(absl::string_view job_id) {
  PgParams params;
  params.Text(job_id).Int32(v1::JOB_STATE_QUEUED).Int32(v1::JOB_STATE_RUNNING);
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result, Run(*connection, sql::kRequestStop, params,
                                        "requesting a stop"));
  if (result.affected() > 0) return absl::OkStatus();
  ASSIGN_OR_RETURN(std::optional<JobRecord> job,
                   ReadAttempt(*connection, job_id));
  if (!job) return absl::NotFoundError(absl::StrCat("job ", job_id));
  return NotStoppableError(job_id, job->state);
}

absl::StatusOr<StoreStats> PostgresJobStore::Stats() {
  Borrowed connection(this);
  ASSIGN_OR_RETURN(
      PgResult result,
      Run(*connection, sql::kStats,
          PgParams().Int32(v1::JOB_STATE_QUEUED).Int32(v1::JOB_STATE_RUNNING),
          "measuring the store"));
  StoreStats stats;
  stats.jobs = result.Int64(0, 0);
  stats.models = result.Int64(0, 1);
  stats.bytes = result.Int64(0, 2);
  stats.queued_jobs = result.Int64(0, 3);
  stats.running_jobs = result.Int64(0, 4);
  return stats;
}

absl::StatusOr<std::vector<JobEvent>> PostgresJobStore::ListJobEvents(
    absl::string_view job_id) {
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result,
                   Run(*connection, sql::kListEvents, PgParams().Text(job_id),
                       "reading a job's history"));
  if (result.rows() == 0) RETURN_IF_ERROR(RequireJob(*connection, job_id));
  std::vector<JobEvent> events;
  for (int row = 0; row < result.rows(); ++row) {
    JobEvent event;
    event.time = result.Time(row, 0);
    event.attempt = result.Int64(row, 1);
    event.replica_id = result.Bytes(row, 2);
    event.kind = result.Bytes(row, 3);
    event.detail = result.Bytes(row, 4);
    events.push_back(std::move(event));
  }
  return events;
}

absl::Status PostgresJobStore::Heartbeat(absl::string_view replica_id,
                                         absl::Time now,
                                         absl::Time forget_before) {
  RETURN_IF_ERROR(CheckReplicaId(replica_id));
  Borrowed connection(this);
  RETURN_IF_ERROR(Run(*connection, sql::kHeartbeat,
                      PgParams().Text(replica_id).Time(now),
                      "recording a heartbeat")
                      .status());
  return Run(*connection, sql::kForgetReplicas, PgParams().Time(forget_before),
             "forgetting silent replicas")
      .status();
}

absl::StatusOr<std::vector<ReplicaRecord>> PostgresJobStore::ListReplicas() {
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result, Run(*connection, sql::kListReplicas,
                                        PgParams(), "listing replicas"));
  std::vector<ReplicaRecord> replicas;
  for (int row = 0; row < result.rows(); ++row) {
    replicas.push_back({result.Bytes(row, 0), result.Time(row, 1)});
  }
  return replicas;
}

std::unique_ptr<JobStore::Subscription> PostgresJobStore::Subscribe(
    absl::string_view job_id, std::function<void()> on_change) {
  return listener_->Subscribe(sql::JobChannel(job_id), std::move(on_change));
}

absl::Status PostgresJobStore::PutModel(const ModelRecord& model) {
  Borrowed connection(this);
  return InsertModel(*connection, model);
}

absl::StatusOr<ModelRecord> PostgresJobStore::GetModel(absl::string_view id) {
  Borrowed connection(this);
  ASSIGN_OR_RETURN(
      PgResult result,
      Run(*connection, sql::kGetModel, PgParams().Text(id), "reading a model"));
  if (result.rows() == 0) {
    return absl::NotFoundError(absl::StrCat("model ", id));
  }
  return ReadModel(result, 0);
}

absl::StatusOr<std::vector<ModelRecord>> PostgresJobStore::ListModels(
    const ListCursor& after, int limit) {
  PgParams params;
  params.Time(after.create_time).Text(after.id).Int64(limit);
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result, Run(*connection, sql::kListModels, params,
                                        "listing models"));
  std::vector<ModelRecord> models;
  for (int row = 0; row < result.rows(); ++row) {
    models.push_back(ReadModel(result, row));
  }
  return models;
}

absl::Status PostgresJobStore::DeleteModel(absl::string_view id) {
  Borrowed connection(this);
  return DeleteRow(*connection, sql::kDeleteModel, "model", id);
}

}  // namespace roboemu::server

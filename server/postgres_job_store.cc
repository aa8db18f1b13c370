#include "server/postgres_job_store.h"

#include <cstdint>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "core/base/status_macros.h"

namespace roboemu::server {
namespace {

// pg_advisory_xact_lock key serialising schema migrations ("roboemu").
constexpr int64_t kMigrationLock = 0x726f626f656d75;

// Migration i takes the schema from version i to i + 1. Ids sort as bytes
// (COLLATE "C"), as in the other stores. The curve and checkpoint of a job
// go with it (ON DELETE CASCADE).
constexpr const char* kMigrations[] = {
    R"sql(
CREATE TABLE jobs (
  id text COLLATE "C" PRIMARY KEY,
  display_name text NOT NULL,
  request bytea NOT NULL,
  state integer NOT NULL,
  create_time timestamptz NOT NULL,
  start_time timestamptz NOT NULL,
  end_time timestamptz NOT NULL,
  error text NOT NULL,
  cycles bigint NOT NULL,
  train_rms_pct double precision NOT NULL,
  test_rms_pct double precision NOT NULL,
  elapsed_seconds double precision NOT NULL,
  stop_reason integer NOT NULL,
  model_id text NOT NULL);
CREATE INDEX jobs_by_time ON jobs (create_time DESC, id DESC);
CREATE INDEX jobs_by_state ON jobs (state, create_time, id);
CREATE TABLE curves (
  job_id text COLLATE "C" NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
  cycle bigint NOT NULL,
  train_rms_pct double precision NOT NULL,
  test_rms_pct double precision NOT NULL,
  learning_rate_hidden double precision NOT NULL,
  learning_rate_output double precision NOT NULL,
  elapsed_seconds double precision NOT NULL,
  noise_applied boolean NOT NULL,
  step_reversed boolean NOT NULL,
  PRIMARY KEY (job_id, cycle));
CREATE TABLE models (
  id text COLLATE "C" PRIMARY KEY,
  job_id text COLLATE "C" NOT NULL,
  create_time timestamptz NOT NULL,
  metadata bytea NOT NULL,
  emulator text NOT NULL);
CREATE INDEX models_by_time ON models (create_time DESC, id DESC);
CREATE TABLE checkpoints (
  job_id text COLLATE "C" PRIMARY KEY REFERENCES jobs (id) ON DELETE CASCADE,
  cycle bigint NOT NULL,
  data bytea NOT NULL);
)sql",
};
static_assert(std::size(kMigrations) == PostgresJobStore::kSchemaVersion);

constexpr char kMetaTable[] =
    "CREATE TABLE IF NOT EXISTS meta (key text PRIMARY KEY, value text NOT "
    "NULL)";

#define ROBOEMU_JOB_COLUMNS                                              \
  "id, display_name, request, state, create_time, start_time, end_time," \
  " error, cycles, train_rms_pct, test_rms_pct, elapsed_seconds,"        \
  " stop_reason, model_id"

// Statements, prepared on each connection on first use.
enum Stmt {
  kLock,
  kReadVersion,
  kWriteVersion,
  kInsertJob,
  kUpdateJob,
  kGetJob,
  kListJobs,
  kDeleteJob,
  kInterrupt,
  kJobExists,
  kAppendCurve,
  kReadCurve,
  kTruncateCurve,
  kInsertModel,
  kGetModel,
  kListModels,
  kDeleteModel,
  kPutCheckpoint,
  kGetCheckpoint,
  kDeleteCheckpoint,
  kStats,
  kNumStmts
};

constexpr const char* kStatements[] = {
    "SELECT pg_advisory_xact_lock($1)",
    "SELECT value FROM meta WHERE key = 'schema_version'",
    "INSERT INTO meta (key, value) VALUES ('schema_version', $1)"
    " ON CONFLICT (key) DO UPDATE SET value = EXCLUDED.value",
    "INSERT INTO jobs (" ROBOEMU_JOB_COLUMNS
    ") VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14)",
    "UPDATE jobs SET display_name = $2, request = $3, state = $4,"
    " create_time = $5, start_time = $6, end_time = $7, error = $8,"
    " cycles = $9, train_rms_pct = $10, test_rms_pct = $11,"
    " elapsed_seconds = $12, stop_reason = $13, model_id = $14"
    " WHERE id = $1",
    "SELECT " ROBOEMU_JOB_COLUMNS " FROM jobs WHERE id = $1",
    // $4 = 0 lists every state.
    "SELECT " ROBOEMU_JOB_COLUMNS
    " FROM jobs"
    " WHERE ($4 = 0 OR state = $4) AND (create_time, id) < ($1, $2)"
    " ORDER BY create_time DESC, id DESC LIMIT $3",
    "DELETE FROM jobs WHERE id = $1",
    "UPDATE jobs SET state = $1, end_time = $2, error = $3"
    " WHERE state IN ($4, $5)",
    "SELECT 1 FROM jobs WHERE id = $1",
    // The job row is share-locked so that no concurrent change of the job
    // slips between the check and the insert.
    "INSERT INTO curves (job_id, cycle, train_rms_pct, test_rms_pct,"
    " learning_rate_hidden, learning_rate_output, elapsed_seconds,"
    " noise_applied, step_reversed)"
    " SELECT $1, p.* FROM unnest($2, $3, $4, $5, $6, $7, $8, $9) AS p"
    " WHERE EXISTS (SELECT 1 FROM jobs WHERE id = $1 FOR SHARE)",
    "SELECT cycle, train_rms_pct, test_rms_pct, learning_rate_hidden,"
    " learning_rate_output, elapsed_seconds, noise_applied, step_reversed"
    " FROM curves WHERE job_id = $1 AND cycle >= $2 ORDER BY cycle LIMIT $3",
    "DELETE FROM curves WHERE job_id = $1 AND cycle > $2",
    "INSERT INTO models (id, job_id, create_time, metadata, emulator)"
    " VALUES ($1, $2, $3, $4, $5)",
    "SELECT id, job_id, create_time, metadata, emulator FROM models"
    " WHERE id = $1",
    "SELECT id, job_id, create_time, metadata, '' FROM models"
    " WHERE (create_time, id) < ($1, $2)"
    " ORDER BY create_time DESC, id DESC LIMIT $3",
    "DELETE FROM models WHERE id = $1",
    // One statement: the previous checkpoint is replaced atomically.
    "INSERT INTO checkpoints (job_id, cycle, data) SELECT $1, $2, $3"
    " WHERE EXISTS (SELECT 1 FROM jobs WHERE id = $1 FOR SHARE)"
    " ON CONFLICT (job_id) DO UPDATE"
    " SET cycle = EXCLUDED.cycle, data = EXCLUDED.data",
    "SELECT cycle, data FROM checkpoints WHERE job_id = $1",
    "DELETE FROM checkpoints WHERE job_id = $1",
    "SELECT (SELECT count(*) FROM jobs), (SELECT count(*) FROM models),"
    " pg_total_relation_size('jobs') + pg_total_relation_size('curves') +"
    " pg_total_relation_size('models') +"
    " pg_total_relation_size('checkpoints') + pg_total_relation_size('meta')",
};
static_assert(std::size(kStatements) == kNumStmts);

#undef ROBOEMU_JOB_COLUMNS

absl::StatusOr<PgResult> Run(PgConnection& connection, Stmt which,
                             const PgParams& params, absl::string_view what) {
  return connection.Execute(which, kStatements[which], params, what);
}

// Binds the job columns in ROBOEMU_JOB_COLUMNS order.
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

absl::StatusOr<std::vector<JobRecord>> ReadJobs(const PgConnection& connection,
                                                const PgResult& result) {
  std::vector<JobRecord> jobs;
  for (int row = 0; row < result.rows(); ++row) {
    JobRecord job;
    job.id = result.Bytes(row, 0);
    job.display_name = result.Bytes(row, 1);
    job.request = result.Bytes(row, 2);
    const int state = result.Int32(row, 3);
    if (!v1::JobState_IsValid(state)) {
      return connection.Error(
          absl::StatusCode::kDataLoss,
          absl::StrCat("job ", job.id, " has state ", state));
    }
    job.state = static_cast<v1::JobState>(state);
    job.create_time = result.Time(row, 4);
    job.start_time = result.Time(row, 5);
    job.end_time = result.Time(row, 6);
    job.error = result.Bytes(row, 7);
    job.cycles = result.Int64(row, 8);
    job.train_rms_pct = result.Double(row, 9);
    job.test_rms_pct = result.Double(row, 10);
    job.elapsed_seconds = result.Double(row, 11);
    const int reason = result.Int32(row, 12);
    if (!v1::StopReason_IsValid(reason)) {
      return connection.Error(
          absl::StatusCode::kDataLoss,
          absl::StrCat("job ", job.id, " has stop reason ", reason));
    }
    job.stop_reason = static_cast<v1::StopReason>(reason);
    job.model_id = result.Bytes(row, 13);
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

absl::Status UpdateJobRow(PgConnection& connection, const JobRecord& job) {
  ASSIGN_OR_RETURN(PgResult result, Run(connection, kUpdateJob, JobParams(job),
                                        absl::StrCat("writing job ", job.id)));
  if (result.affected() == 0) {
    return absl::NotFoundError(absl::StrCat("job ", job.id));
  }
  return absl::OkStatus();
}

absl::Status InsertModel(PgConnection& connection, const ModelRecord& model) {
  PgParams params;
  params.Text(model.id)
      .Text(model.job_id)
      .Time(model.create_time)
      .Bytes(model.metadata)
      .Text(model.emulator);
  return Run(connection, kInsertModel, params,
             absl::StrCat("writing model ", model.id))
      .status();
}

// NotFound unless the job exists.
absl::Status CheckJobExists(PgConnection& connection, absl::string_view id) {
  ASSIGN_OR_RETURN(PgResult result, Run(connection, kJobExists,
                                        PgParams().Text(id), "reading job"));
  if (result.rows() == 0) return absl::NotFoundError(absl::StrCat("job ", id));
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
  return std::unique_ptr<PostgresJobStore>(
      new PostgresJobStore(std::move(connections)));
}

PostgresJobStore::PostgresJobStore(
    std::vector<std::unique_ptr<PgConnection>> connections)
    : connections_(std::move(connections)) {
  absl::MutexLock lock(&mu_);
  for (const auto& connection : connections_) idle_.push_back(connection.get());
}

absl::Status PostgresJobStore::Migrate(PgConnection& connection) {
  return connection.Transaction([&]() -> absl::Status {
    // Released at COMMIT or ROLLBACK; a second process blocks here until
    // the first has finished migrating.
    RETURN_IF_ERROR(Run(connection, kLock, PgParams().Int64(kMigrationLock),
                        "locking the schema")
                        .status());
    RETURN_IF_ERROR(connection.Exec(kMetaTable, "creating table meta"));
    ASSIGN_OR_RETURN(PgResult result, Run(connection, kReadVersion, PgParams(),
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
          kMigrations[from],
          absl::StrCat("migrating the schema to version ", from + 1)));
    }
    if (version == kSchemaVersion) return absl::OkStatus();
    return Run(connection, kWriteVersion,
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
  Borrowed connection(this);
  return Run(*connection, kInsertJob, JobParams(job),
             absl::StrCat("writing job ", job.id))
      .status();
}

absl::Status PostgresJobStore::UpdateJob(const JobRecord& job) {
  Borrowed connection(this);
  return UpdateJobRow(*connection, job);
}

absl::Status PostgresJobStore::FinishJob(const JobRecord& job,
                                         const ModelRecord* model) {
  Borrowed connection(this);
  PgConnection& c = *connection;
  return c.Transaction([&]() -> absl::Status {
    RETURN_IF_ERROR(UpdateJobRow(c, job));
    RETURN_IF_ERROR(Run(c, kDeleteCheckpoint, PgParams().Text(job.id),
                        "deleting a checkpoint")
                        .status());
    if (model != nullptr) RETURN_IF_ERROR(InsertModel(c, *model));
    return absl::OkStatus();
  });
}

absl::StatusOr<JobRecord> PostgresJobStore::GetJob(absl::string_view id) {
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result, Run(*connection, kGetJob,
                                        PgParams().Text(id), "reading job"));
  ASSIGN_OR_RETURN(std::vector<JobRecord> jobs, ReadJobs(*connection, result));
  if (jobs.empty()) return absl::NotFoundError(absl::StrCat("job ", id));
  return std::move(jobs.front());
}

absl::StatusOr<std::vector<JobRecord>> PostgresJobStore::ListJobs(
    std::optional<v1::JobState> state, const ListCursor& after, int limit) {
  Borrowed connection(this);
  PgParams params;
  params.Time(after.create_time)
      .Text(after.id)
      .Int64(limit)
      .Int32(state.value_or(v1::JOB_STATE_UNSPECIFIED));
  ASSIGN_OR_RETURN(PgResult result,
                   Run(*connection, kListJobs, params, "listing jobs"));
  return ReadJobs(*connection, result);
}

absl::Status PostgresJobStore::DeleteJob(absl::string_view id) {
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result, Run(*connection, kDeleteJob,
                                        PgParams().Text(id), "deleting a job"));
  if (result.affected() == 0) {
    return absl::NotFoundError(absl::StrCat("job ", id));
  }
  return absl::OkStatus();
}

absl::StatusOr<int> PostgresJobStore::InterruptUnfinishedJobs(
    absl::Time now, absl::string_view error) {
  Borrowed connection(this);
  PgParams params;
  params.Int32(v1::JOB_STATE_INTERRUPTED)
      .Time(now)
      .Text(error)
      .Int32(v1::JOB_STATE_QUEUED)
      .Int32(v1::JOB_STATE_RUNNING);
  ASSIGN_OR_RETURN(PgResult result,
                   Run(*connection, kInterrupt, params, "interrupting jobs"));
  return static_cast<int>(result.affected());
}

absl::Status PostgresJobStore::AppendCurve(
    absl::string_view job_id, absl::Span<const CycleReport> points) {
  std::vector<int64_t> cycles;
  std::vector<double> train, test, rate_hidden, rate_output, elapsed;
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
  }
  PgParams params;
  params.Text(job_id)
      .Int64Array(cycles)
      .DoubleArray(train)
      .DoubleArray(test)
      .DoubleArray(rate_hidden)
      .DoubleArray(rate_output)
      .DoubleArray(elapsed)
      .BoolArray(noise)
      .BoolArray(reversed);
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result,
                   Run(*connection, kAppendCurve, params,
                       absl::StrCat("appending to the curve of ", job_id)));
  if (result.affected() == 0) return CheckJobExists(*connection, job_id);
  return absl::OkStatus();
}

absl::StatusOr<std::vector<CycleReport>> PostgresJobStore::ReadCurve(
    absl::string_view job_id, int64_t from_cycle, int limit) {
  Borrowed connection(this);
  PgParams params;
  params.Text(job_id).Int64(from_cycle).Int64(limit);
  ASSIGN_OR_RETURN(PgResult result,
                   Run(*connection, kReadCurve, params, "reading a curve"));
  if (result.rows() == 0) RETURN_IF_ERROR(CheckJobExists(*connection, job_id));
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
    points.push_back(point);
  }
  return points;
}

absl::Status PostgresJobStore::PutCheckpoint(
    const CheckpointRecord& checkpoint) {
  Borrowed connection(this);
  PgParams params;
  params.Text(checkpoint.job_id).Int64(checkpoint.cycle).Bytes(checkpoint.data);
  ASSIGN_OR_RETURN(
      PgResult result,
      Run(*connection, kPutCheckpoint, params,
          absl::StrCat("writing the checkpoint of ", checkpoint.job_id)));
  if (result.affected() == 0) {
    return CheckJobExists(*connection, checkpoint.job_id);
  }
  return absl::OkStatus();
}

absl::StatusOr<CheckpointRecord> PostgresJobStore::GetCheckpoint(
    absl::string_view job_id) {
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result,
                   Run(*connection, kGetCheckpoint, PgParams().Text(job_id),
                       "reading a checkpoint"));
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
    RETURN_IF_ERROR(UpdateJobRow(c, job));
    return Run(c, kTruncateCurve, PgParams().Text(job.id).Int64(after_cycle),
               "trimming a curve")
        .status();
  });
}

absl::StatusOr<StoreStats> PostgresJobStore::Stats() {
  Borrowed connection(this);
  ASSIGN_OR_RETURN(PgResult result,
                   Run(*connection, kStats, PgParams(), "measuring the store"));
  StoreStats stats;
  stats.jobs = result.Int64(0, 0);
  stats.models = result.Int64(0, 1);
  stats.bytes = result.Int64(0, 2);
  return stats;
}

absl::Status PostgresJobStore::PutModel(const ModelRecord& model) {
  Borrowed connection(this);
  return InsertModel(*connection, model);
}

absl::StatusOr<ModelRecord> PostgresJobStore::GetModel(absl::string_view id) {
  Borrowed connection(this);
  ASSIGN_OR_RETURN(
      PgResult result,
      Run(*connection, kGetModel, PgParams().Text(id), "reading a model"));
  if (result.rows() == 0) {
    return absl::NotFoundError(absl::StrCat("model ", id));
  }
  return ReadModel(result, 0);
}

absl::StatusOr<std::vector<ModelRecord>> PostgresJobStore::ListModels(
    const ListCursor& after, int limit) {
  Borrowed connection(this);
  PgParams params;
  params.Time(after.create_time).Text(after.id).Int64(limit);
  ASSIGN_OR_RETURN(PgResult result,
                   Run(*connection, kListModels, params, "listing models"));
  std::vector<ModelRecord> models;
  for (int row = 0; row < result.rows(); ++row) {
    models.push_back(ReadModel(result, row));
  }
  return models;
}

absl::Status PostgresJobStore::DeleteModel(absl::string_view id) {
  Borrowed connection(this);
  ASSIGN_OR_RETURN(
      PgResult result,
      Run(*connection, kDeleteModel, PgParams().Text(id), "deleting a model"));
  if (result.affected() == 0) {
    return absl::NotFoundError(absl::StrCat("model ", id));
  }
  return absl::OkStatus();
}

}  // namespace roboemu::server

#include "server/sqlite_job_store.h"

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "core/base/status_macros.h"
#include "server/sqlite_values.h"

namespace roboemu::server {

using sqlite::BindBlob;
using sqlite::BindDouble;
using sqlite::BindText;
using sqlite::ColumnDouble;
using sqlite::ColumnText;
using sqlite::ColumnTime;
using sqlite::FromMicros;
using sqlite::StmtReset;
using sqlite::ToMicros;

absl::StatusOr<std::unique_ptr<SqliteJobStore>> SqliteJobStore::Open(
    const Options& options) {
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(
      options.path.c_str(), &db,
      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
      nullptr);
  if (rc != SQLITE_OK) {
    std::string message = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return absl::UnavailableError(
        absl::StrCat("store: cannot open ", options.path, ": ", message));
  }
  std::unique_ptr<SqliteJobStore> store(new SqliteJobStore(db, options.path));
  absl::Status status = store->Init(options);
  if (!status.ok()) {
    // Start-up prints this one line: it must say which file.
    if (!absl::StrContains(status.message(), options.path)) {
      status = absl::Status(status.code(), absl::StrCat(status.message(), " (",
                                                        options.path, ")"));
    }
    return status;
  }
  return store;
}

absl::Status SqliteJobStore::Init(const Options& options) {
  absl::MutexLock lock(&mu_);
  sqlite3_busy_timeout(db_, options.busy_timeout_ms);
  auto exec = [this](const char* sql) -> absl::Status {
    char* message = nullptr;
    const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, &message);
    if (rc == SQLITE_OK) return absl::OkStatus();
    std::string text = message != nullptr ? message : sqlite3_errstr(rc);
    sqlite3_free(message);
    if (rc == SQLITE_NOTADB || rc == SQLITE_CORRUPT) {
      return absl::DataLossError(absl::StrCat("store: ", text));
    }
    return absl::InternalError(absl::StrCat("store: ", text));
  };
  // WAL lets readers in other processes proceed during a write.
  RETURN_IF_ERROR(exec("PRAGMA journal_mode=WAL"));
  RETURN_IF_ERROR(exec("PRAGMA synchronous=NORMAL"));
  auto migrate = [&]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) -> absl::Status {
    RETURN_IF_ERROR(exec(kSchema));
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db_,
                           "SELECT value FROM meta WHERE key='schema_version'",
                           -1, &stmt, nullptr) != SQLITE_OK) {
      return Error("store: reading schema version");
    }
    // No version row: the schema was created just now, at version 1.
    std::string text = "1";
    const bool found = sqlite3_step(stmt) == SQLITE_ROW;
    if (found) text = ColumnText(stmt, 0);
    sqlite3_finalize(stmt);
    int version = 0;
    if (!absl::SimpleAtoi(text, &version) || version < 1) {
      return absl::DataLossError(absl::StrCat(
          "store: meta.schema_version: must be a positive integer, got \"",
          text, "\""));
    }
    if (version > kSchemaVersion) {
      return absl::FailedPreconditionError(
          NewerSchemaMessage(version, kSchemaVersion));
    }
    if (found && version == kSchemaVersion) return absl::OkStatus();
    for (int from = version; from < kSchemaVersion; ++from) {
      if (kMigrations[from - 1] == nullptr) {
        return absl::InternalError(
            absl::StrCat("store: no migration from version ", from));
      }
      RETURN_IF_ERROR(exec(kMigrations[from - 1]));
    }
    const std::string write = absl::StrCat(
        "INSERT OR REPLACE INTO meta (key, value) VALUES ('schema_version', '",
        kSchemaVersion, "')");
    return exec(write.c_str());
  };
  RETURN_IF_ERROR(exec("BEGIN IMMEDIATE"));
  if (absl::Status migrated = migrate(); !migrated.ok()) {
    exec("ROLLBACK").IgnoreError();
    return migrated;
  }
  RETURN_IF_ERROR(exec("COMMIT"));
  for (int i = 0; i < kNumStmts; ++i) {
    if (kStatements[i] == nullptr) {
      return absl::InternalError(
          absl::StrCat("store: statement ", i, " has no SQL"));
    }
    if (sqlite3_prepare_v3(db_, kStatements[i], -1, SQLITE_PREPARE_PERSISTENT,
                           &stmts_[i], nullptr) != SQLITE_OK) {
      return Error(absl::StrCat("store: preparing ", kStatements[i]));
    }
  }
  return ProbeWritable();
}

absl::Status SqliteJobStore::ProbeWritable() {
  // An existing database needs no schema write, so without this probe a
  // read-only file would open fine and fail at the first job.
  char* message = nullptr;
  const int rc = sqlite3_exec(
      db_,
      "BEGIN IMMEDIATE; INSERT OR REPLACE INTO meta (key, value) VALUES "
      "('write_probe', '1'); DELETE FROM meta WHERE key='write_probe'; COMMIT",
      nullptr, nullptr, &message);
  if (rc == SQLITE_OK) return absl::OkStatus();
  std::string text = message != nullptr ? message : sqlite3_errstr(rc);
  sqlite3_free(message);
  sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  return absl::FailedPreconditionError(
      absl::StrCat("store: ", path_, " is not writable: ", text));
}

SqliteJobStore::~SqliteJobStore() {
  absl::MutexLock lock(&mu_);
  for (sqlite3_stmt* stmt : stmts_) sqlite3_finalize(stmt);
  sqlite3_close(db_);
}

absl::Status SqliteJobStore::Error(absl::string_view what) {
  const int code = sqlite3_errcode(db_);
  std::string message = absl::StrCat(what, ": ", sqlite3_errmsg(db_));
  if (code == SQLITE_CORRUPT || code == SQLITE_NOTADB) {
    return absl::DataLossError(message);
  }
  if (code == SQLITE_BUSY || code == SQLITE_LOCKED) {
    return absl::UnavailableError(message);
  }
  if ((code & 0xff) == SQLITE_CONSTRAINT) {
    return absl::AlreadyExistsError(message);
  }
  return absl::InternalError(message);
}

absl::Status SqliteJobStore::Step(sqlite3_stmt* stmt, absl::string_view what) {
  StmtReset reset(stmt);
  const int rc = sqlite3_step(stmt);
  if (rc != SQLITE_DONE && rc != SQLITE_ROW) return Error(what);
  return absl::OkStatus();
}

template <typename Fn>
absl::Status SqliteJobStore::Transaction(Fn body) {
  RETURN_IF_ERROR(Step(stmts_[kBegin], "store: begin"));
  absl::Status status = body();
  if (status.ok()) status = Step(stmts_[kCommit], "store: commit");
  if (!status.ok()) Step(stmts_[kRollback], "store: rollback").IgnoreError();
  return status;
}

absl::Status SqliteJobStore::WriteJob(Stmt which, const JobRecord& job,
                                      int64_t attempt) {
  if (attempt < 0) return CheckAttempt(job.id, attempt, nullptr);
  sqlite3_stmt* stmt = stmts_[which];
  StmtReset reset(stmt);
  BindText(stmt, 1, job.display_name);
  BindBlob(stmt, 2, job.request);
  sqlite3_bind_int(stmt, 3, static_cast<int>(job.state));
  sqlite3_bind_int64(stmt, 4, ToMicros(job.create_time));
  sqlite3_bind_int64(stmt, 5, ToMicros(job.start_time));
  sqlite3_bind_int64(stmt, 6, ToMicros(job.end_time));
  BindText(stmt, 7, job.error);
  sqlite3_bind_int64(stmt, 8, job.cycles);
  BindDouble(stmt, 9, job.train_rms_pct);
  BindDouble(stmt, 10, job.test_rms_pct);
  BindDouble(stmt, 11, job.elapsed_seconds);
  sqlite3_bind_int(stmt, 12, static_cast<int>(job.stop_reason));
  BindText(stmt, 13, job.model_id);
  BindText(stmt, 14, job.id);
  if (which == kInsertJob) {
    sqlite3_bind_int64(stmt, 15, job.attempt);
    BindText(stmt, 16, job.replica_id);
    sqlite3_bind_int64(stmt, 17, ToMicros(job.lease_deadline));
    sqlite3_bind_int(stmt, 18, job.stop_requested ? 1 : 0);
  } else {
    sqlite3_bind_int64(stmt, 15, attempt);
    sqlite3_bind_int(stmt, 16, v1::JOB_STATE_RUNNING);
  }
  if (sqlite3_step(stmt) != SQLITE_DONE) {
    return Error(absl::StrCat("store: writing job ", job.id));
  }
  if (which == kUpdateJob && sqlite3_changes(db_) == 0) {
    return RejectedWrite(job.id, attempt);
  }
  return absl::OkStatus();
}

absl::StatusOr<std::optional<JobRecord>> SqliteJobStore::ReadAttempt(
    absl::string_view id) {
  sqlite3_stmt* stmt = stmts_[kJobAttempt];
  StmtReset reset(stmt);
  BindText(stmt, 1, id);
  const int rc = sqlite3_step(stmt);
  if (rc == SQLITE_DONE) return std::nullopt;
  if (rc != SQLITE_ROW) return Error("store: reading a job's attempt");
  JobRecord job;
  job.attempt = sqlite3_column_int64(stmt, 0);
  job.state = static_cast<v1::JobState>(sqlite3_column_int(stmt, 1));
  return job;
}

absl::Status SqliteJobStore::RejectedWrite(absl::string_view id,
                                           int64_t attempt) {
  ASSIGN_OR_RETURN(std::optional<JobRecord> current, ReadAttempt(id));
  return RejectedWriteError(id, attempt, current ? &*current : nullptr);
}

absl::Status SqliteJobStore::TrimCurve(absl::string_view id,
                                       int64_t after_cycle) {
  sqlite3_stmt* stmt = stmts_[kTruncateCurve];
  StmtReset reset(stmt);
  BindText(stmt, 1, id);
  sqlite3_bind_int64(stmt, 2, after_cycle);
  if (sqlite3_step(stmt) != SQLITE_DONE) return Error("store: trim curve");
  return absl::OkStatus();
}

absl::Status SqliteJobStore::CreateJob(const JobRecord& job) {
  absl::MutexLock lock(&mu_);
  return WriteJob(kInsertJob, job, kNoAttempt);
}

absl::Status SqliteJobStore::UpdateJob(const JobRecord& job, int64_t attempt) {
  absl::MutexLock lock(&mu_);
  return WriteJob(kUpdateJob, job, attempt);
}

absl::Status SqliteJobStore::InsertModel(const ModelRecord& model) {
  sqlite3_stmt* stmt = stmts_[kInsertModel];
  StmtReset reset(stmt);
  BindText(stmt, 1, model.id);
  BindText(stmt, 2, model.job_id);
  sqlite3_bind_int64(stmt, 3, ToMicros(model.create_time));
  BindBlob(stmt, 4, model.metadata);
  BindText(stmt, 5, model.emulator);
  if (sqlite3_step(stmt) != SQLITE_DONE) {
    return Error(absl::StrCat("store: writing model ", model.id));
  }
  return absl::OkStatus();
}

absl::Status SqliteJobStore::FinishJob(const JobRecord& job,
                                       const ModelRecord* model,
                                       int64_t attempt) {
  absl::MutexLock lock(&mu_);
  return Transaction([&]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    RETURN_IF_ERROR(WriteJob(kUpdateJob, job, attempt));
    RETURN_IF_ERROR(
        StepWithId(kDeleteCheckpoint, job.id, "store: delete checkpoint"));
    if (model != nullptr) RETURN_IF_ERROR(InsertModel(*model));
    return absl::OkStatus();
  });
}

absl::StatusOr<std::vector<JobRecord>> SqliteJobStore::ReadJobs(
    sqlite3_stmt* stmt) {
  std::vector<JobRecord> jobs;
  int rc;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    JobRecord job;
    job.id = ColumnText(stmt, 0);
    job.display_name = ColumnText(stmt, 1);
    job.request = ColumnText(stmt, 2);
    ASSIGN_OR_RETURN(job.state,
                     StoredEnum<v1::JobState>(sqlite3_column_int(stmt, 3),
                                              v1::JobState_IsValid, "store",
                                              job.id, "state"));
    job.create_time = FromMicros(sqlite3_column_int64(stmt, 4));
    job.start_time = FromMicros(sqlite3_column_int64(stmt, 5));
    job.end_time = FromMicros(sqlite3_column_int64(stmt, 6));
    job.error = ColumnText(stmt, 7);
    job.cycles = sqlite3_column_int64(stmt, 8);
    job.train_rms_pct = ColumnDouble(stmt, 9);
    job.test_rms_pct = ColumnDouble(stmt, 10);
    job.elapsed_seconds = ColumnDouble(stmt, 11);
    ASSIGN_OR_RETURN(job.stop_reason,
                     StoredEnum<v1::StopReason>(sqlite3_column_int(stmt, 12),
                                                v1::StopReason_IsValid, "store",
                                                job.id, "stop reason"));
    job.model_id = ColumnText(stmt, 13);
    job.attempt = sqlite3_column_int64(stmt, 14);
    job.replica_id = ColumnText(stmt, 15);
    job.lease_deadline = ColumnTime(stmt, 16);
    job.stop_requested = sqlite3_column_int(stmt, 17) != 0;
    jobs.push_back(std::move(job));
  }
  if (rc != SQLITE_DONE) return Error("store: reading jobs");
  return jobs;
}

absl::StatusOr<JobRecord> SqliteJobStore::GetJob(absl::string_view id) {
  absl::MutexLock lock(&mu_);
  sqlite3_stmt* stmt = stmts_[kGetJob];
  StmtReset reset(stmt);
  BindText(stmt, 1, id);
  ASSIGN_OR_RETURN(std::vector<JobRecord> jobs, ReadJobs(stmt));
  if (jobs.empty()) return absl::NotFoundError(absl::StrCat("job ", id));
  return std::move(jobs.front());
}

absl::StatusOr<std::vector<JobRecord>> SqliteJobStore::ListJobs(
    std::optional<v1::JobState> state, const ListCursor& after, int limit) {
  absl::MutexLock lock(&mu_);
  sqlite3_stmt* stmt = stmts_[state.has_value() ? kListJobsByState : kListJobs];
  StmtReset reset(stmt);
  sqlite3_bind_int64(stmt, 1, ToMicros(after.create_time));
  BindText(stmt, 2, after.id);
  sqlite3_bind_int(stmt, 3, limit);
  if (state.has_value()) sqlite3_bind_int(stmt, 4, static_cast<int>(*state));
  return ReadJobs(stmt);
}

absl::Status SqliteJobStore::DeleteJob(absl::string_view id) {
  absl::MutexLock lock(&mu_);
  return Transaction([&]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) -> absl::Status {
    {
      sqlite3_stmt* stmt = stmts_[kDeleteJob];
      StmtReset reset(stmt);
      BindText(stmt, 1, id);
      if (sqlite3_step(stmt) != SQLITE_DONE) return Error("store: delete job");
      if (sqlite3_changes(db_) == 0) {
        return absl::NotFoundError(absl::StrCat("job ", id));
      }
    }
    RETURN_IF_ERROR(StepWithId(kDeleteCurve, id, "store: delete curve"));
    return StepWithId(kDeleteCheckpoint, id, "store: delete checkpoint");
  });
}

absl::StatusOr<int> SqliteJobStore::InterruptRunningJobs(
    absl::Time now, absl::string_view error) {
  absl::MutexLock lock(&mu_);
  sqlite3_stmt* stmt = stmts_[kInterrupt];
  StmtReset reset(stmt);
  sqlite3_bind_int(stmt, 1, v1::JOB_STATE_INTERRUPTED);
  sqlite3_bind_int64(stmt, 2, ToMicros(now));
  BindText(stmt, 3, error);
  sqlite3_bind_int(stmt, 4, v1::JOB_STATE_RUNNING);
  if (sqlite3_step(stmt) != SQLITE_DONE) return Error("store: interrupt jobs");
  return sqlite3_changes(db_);
}

absl::Status SqliteJobStore::AppendCurve(absl::string_view job_id,
                                         absl::Span<const CycleReport> points,
                                         int64_t attempt) {
  absl::MutexLock lock(&mu_);
  if (points.empty() || attempt < 0) {
    ASSIGN_OR_RETURN(std::optional<JobRecord> current, ReadAttempt(job_id));
    return CheckAttempt(job_id, attempt, current ? &*current : nullptr);
  }
  return Transaction([&]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) -> absl::Status {
    sqlite3_stmt* stmt = stmts_[kInsertPoint];
    for (const CycleReport& point : points) {
      StmtReset reset(stmt);
      BindText(stmt, 1, job_id);
      sqlite3_bind_int64(stmt, 2, point.cycle);
      BindDouble(stmt, 3, point.train_rms_pct);
      BindDouble(stmt, 4, point.test_rms_pct);
      BindDouble(stmt, 5, point.learning_rate_hidden);
      BindDouble(stmt, 6, point.learning_rate_output);
      BindDouble(stmt, 7, point.elapsed_seconds);
      sqlite3_bind_int(stmt, 8, point.noise_applied ? 1 : 0);
      sqlite3_bind_int(stmt, 9, point.step_reversed ? 1 : 0);
      sqlite3_bind_int64(stmt, 10, attempt);
      sqlite3_bind_int(stmt, 11, v1::JOB_STATE_RUNNING);
      BindDouble(stmt, 12, point.cost);
      BindDouble(stmt, 13, point.success_rate);
      BindDouble(stmt, 14, point.collision_rate);
      if (sqlite3_step(stmt) != SQLITE_DONE) {
        return Error(absl::StrCat("store: append curve of ", job_id));
      }
      if (sqlite3_changes(db_) == 0) return RejectedWrite(job_id, attempt);
    }
    return absl::OkStatus();
  });
}

absl::StatusOr<std::vector<CycleReport>> SqliteJobStore::ReadCurve(
    absl::string_view job_id, int64_t from_cycle, int limit) {
  absl::MutexLock lock(&mu_);
  {
    sqlite3_stmt* stmt = stmts_[kJobExists];
    StmtReset reset(stmt);
    BindText(stmt, 1, job_id);
    const int rc = sqlite3_step(stmt);
    if (rc == SQLITE_DONE)
      return absl::NotFoundError(absl::StrCat("job ", job_id));
    if (rc != SQLITE_ROW) return Error("store: read curve");
  }
  sqlite3_stmt* stmt = stmts_[kReadCurve];
  StmtReset reset(stmt);
  BindText(stmt, 1, job_id);
  sqlite3_bind_int64(stmt, 2, from_cycle);
  sqlite3_bind_int(stmt, 3, limit);
  std::vector<CycleReport> points;
  int rc;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    CycleReport point;
    point.cycle = sqlite3_column_int64(stmt, 0);
    point.train_rms_pct = ColumnDouble(stmt, 1);
    point.test_rms_pct = ColumnDouble(stmt, 2);
    point.learning_rate_hidden = ColumnDouble(stmt, 3);
    point.learning_rate_output = ColumnDouble(stmt, 4);
    point.elapsed_seconds = ColumnDouble(stmt, 5);
    point.noise_applied = sqlite3_column_int(stmt, 6) != 0;
    point.step_reversed = sqlite3_column_int(stmt, 7) != 0;
    point.cost = ColumnDouble(stmt, 8);
    point.success_rate = ColumnDouble(stmt, 9);
    point.collision_rate = ColumnDouble(stmt, 10);
    points.push_back(point);
  }
  if (rc != SQLITE_DONE) return Error("store: read curve");
  return points;
}

absl::Status SqliteJobStore::StepWithId(Stmt which, absl::string_view id,
                                        absl::string_view what) {
  sqlite3_stmt* stmt = stmts_[which];
  StmtReset reset(stmt);
  BindText(stmt, 1, id);
  if (sqlite3_step(stmt) != SQLITE_DONE) return Error(what);
  return absl::OkStatus();
}

absl::StatusOr<int64_t> SqliteJobStore::QueryInt(Stmt which,
                                                 absl::string_view what) {
  sqlite3_stmt* stmt = stmts_[which];
  StmtReset reset(stmt);
  if (sqlite3_step(stmt) != SQLITE_ROW) return Error(what);
  return sqlite3_column_int64(stmt, 0);
}

absl::Status SqliteJobStore::PutCheckpoint(const CheckpointRecord& checkpoint,
                                           int64_t attempt) {
  absl::MutexLock lock(&mu_);
  if (attempt < 0) return CheckAttempt(checkpoint.job_id, attempt, nullptr);
  // One statement is one transaction: the previous checkpoint is replaced
  // atomically, never lost before the new one is durable.
  sqlite3_stmt* stmt = stmts_[kPutCheckpoint];
  StmtReset reset(stmt);
  BindText(stmt, 1, checkpoint.job_id);
  sqlite3_bind_int64(stmt, 2, checkpoint.cycle);
  BindBlob(stmt, 3, checkpoint.data);
  sqlite3_bind_int64(stmt, 4, attempt);
  sqlite3_bind_int(stmt, 5, v1::JOB_STATE_RUNNING);
  if (sqlite3_step(stmt) != SQLITE_DONE) {
    return Error(
        absl::StrCat("store: writing checkpoint of ", checkpoint.job_id));
  }
  if (sqlite3_changes(db_) == 0) {
    return RejectedWrite(checkpoint.job_id, attempt);
  }
  return absl::OkStatus();
}

absl::StatusOr<CheckpointRecord> SqliteJobStore::GetCheckpoint(
    absl::string_view job_id) {
  absl::MutexLock lock(&mu_);
  sqlite3_stmt* stmt = stmts_[kGetCheckpoint];
  StmtReset reset(stmt);
  BindText(stmt, 1, job_id);
  const int rc = sqlite3_step(stmt);
  if (rc == SQLITE_DONE) {
    return absl::NotFoundError(absl::StrCat("checkpoint of job ", job_id));
  }
  if (rc != SQLITE_ROW) return Error("store: read checkpoint");
  CheckpointRecord checkpoint;
  checkpoint.job_id = std::string(job_id);
  checkpoint.cycle = sqlite3_column_int64(stmt, 0);
  checkpoint.data = ColumnText(stmt, 1);
  return checkpoint;
}

absl::Status SqliteJobStore::ResumeJob(const JobRecord& job,
                                       int64_t after_cycle) {
  absl::MutexLock lock(&mu_);
  return Transaction([&]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) -> absl::Status {
    RETURN_IF_ERROR(WriteJob(kUpdateJob, job, kNoAttempt));
    RETURN_IF_ERROR(StepWithId(kClearLease, job.id, "store: clear lease"));
    return TrimCurve(job.id, after_cycle);
  });
}

absl::StatusOr<std::optional<JobRecord>> SqliteJobStore::ClaimNextQueuedJob(
    absl::string_view replica_id, absl::Time lease_deadline, absl::Time now) {
  RETURN_IF_ERROR(CheckReplicaId(replica_id));
  absl::MutexLock lock(&mu_);
  sqlite3_stmt* stmt = stmts_[kClaim];
  StmtReset reset(stmt);
  sqlite3_bind_int(stmt, 1, v1::JOB_STATE_RUNNING);
  BindText(stmt, 2, replica_id);
  sqlite3_bind_int64(stmt, 3, ToMicros(lease_deadline));
  sqlite3_bind_int64(stmt, 4, ToMicros(now));
  sqlite3_bind_int(stmt, 5, v1::JOB_STATE_QUEUED);
  ASSIGN_OR_RETURN(std::vector<JobRecord> claimed, ReadJobs(stmt));
  if (claimed.empty()) return std::nullopt;
  return std::move(claimed.front());
}

absl::StatusOr<bool> SqliteJobStore::RenewLease(absl::string_view job_id,
                                                int64_t attempt,
                                                absl::Time lease_deadline) {
  RETURN_IF_ERROR(CheckClaimedAttempt(attempt));
  absl::MutexLock lock(&mu_);
  sqlite3_stmt* stmt = stmts_[kRenewLease];
  StmtReset reset(stmt);
  BindText(stmt, 1, job_id);
  sqlite3_bind_int64(stmt, 2, attempt);
  sqlite3_bind_int64(stmt, 3, ToMicros(lease_deadline));
  sqlite3_bind_int(stmt, 4, v1::JOB_STATE_RUNNING);
  const int rc = sqlite3_step(stmt);
  if (rc == SQLITE_ROW) return sqlite3_column_int(stmt, 0) != 0;
  if (rc != SQLITE_DONE) return Error("store: renew lease");
  return RejectedWrite(job_id, attempt);
}

absl::StatusOr<int> SqliteJobStore::RequeueExpiredLeases(absl::Time now) {
  absl::MutexLock lock(&mu_);
  int count = 0;
  // Both statements pick the same jobs: nothing else writes in between.
  RETURN_IF_ERROR(
      Transaction([&]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) -> absl::Status {
        for (Stmt which : {kTrimExpiredCurves, kRequeueExpired}) {
          sqlite3_stmt* stmt = stmts_[which];
          StmtReset reset(stmt);
          sqlite3_bind_int(stmt, 1, v1::JOB_STATE_RUNNING);
          sqlite3_bind_int64(stmt, 2, ToMicros(now));
          if (which == kRequeueExpired) {
            sqlite3_bind_int(stmt, 3, v1::JOB_STATE_QUEUED);
          }
          if (sqlite3_step(stmt) != SQLITE_DONE) {
            return Error("store: requeue expired leases");
          }
        }
        count = sqlite3_changes(db_);
        return absl::OkStatus();
      }));
  return count;
}

absl::Status SqliteJobStore::RequestStop(absl::string_view job_id) {
  absl::MutexLock lock(&mu_);
  sqlite3_stmt* stmt = stmts_[kRequestStop];
  StmtReset reset(stmt);
  BindText(stmt, 1, job_id);
  sqlite3_bind_int(stmt, 2, v1::JOB_STATE_QUEUED);
  sqlite3_bind_int(stmt, 3, v1::JOB_STATE_RUNNING);
  if (sqlite3_step(stmt) != SQLITE_DONE) return Error("store: request stop");
  if (sqlite3_changes(db_) > 0) return absl::OkStatus();
  ASSIGN_OR_RETURN(std::optional<JobRecord> current, ReadAttempt(job_id));
  if (!current) return absl::NotFoundError(absl::StrCat("job ", job_id));
  return NotStoppableError(job_id, current->state);
}

absl::StatusOr<StoreStats> SqliteJobStore::Stats() {
  absl::MutexLock lock(&mu_);
  StoreStats stats;
  ASSIGN_OR_RETURN(stats.jobs, QueryInt(kCountJobs, "store: count jobs"));
  ASSIGN_OR_RETURN(stats.models, QueryInt(kCountModels, "store: count models"));
  ASSIGN_OR_RETURN(stats.queued_jobs, QueryInt(kCountQueued, "store: count"));
  ASSIGN_OR_RETURN(stats.running_jobs, QueryInt(kCountRunning, "store: count"));
  const bool on_disk =
      !path_.empty() && path_ != ":memory:" && path_.rfind("file:", 0) != 0;
  if (!on_disk) {
    ASSIGN_OR_RETURN(stats.bytes, QueryInt(kPageBytes, "store: page count"));
    return stats;
  }
  for (const std::string& file : {path_, path_ + "-wal"}) {
    std::error_code error;
    const std::uintmax_t size = std::filesystem::file_size(file, error);
    if (!error) stats.bytes += static_cast<int64_t>(size);
  }
  return stats;
}

absl::Status SqliteJobStore::CheckIntegrity() {
  absl::MutexLock lock(&mu_);
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, "PRAGMA integrity_check", -1, &stmt, nullptr) !=
      SQLITE_OK) {
    return Error("store: integrity check");
  }
  std::string first;
  if (sqlite3_step(stmt) == SQLITE_ROW) first = ColumnText(stmt, 0);
  sqlite3_finalize(stmt);
  if (first == "ok") return absl::OkStatus();
  return absl::DataLossError(absl::StrCat("store: integrity check: ", first));
}

absl::Status SqliteJobStore::PutModel(const ModelRecord& model) {
  absl::MutexLock lock(&mu_);
  return InsertModel(model);
}

absl::StatusOr<ModelRecord> SqliteJobStore::GetModel(absl::string_view id) {
  absl::MutexLock lock(&mu_);
  sqlite3_stmt* stmt = stmts_[kGetModel];
  StmtReset reset(stmt);
  BindText(stmt, 1, id);
  const int rc = sqlite3_step(stmt);
  if (rc == SQLITE_DONE) return absl::NotFoundError(absl::StrCat("model ", id));
  if (rc != SQLITE_ROW) return Error("store: read model");
  ModelRecord model;
  model.id = ColumnText(stmt, 0);
  model.job_id = ColumnText(stmt, 1);
  model.create_time = FromMicros(sqlite3_column_int64(stmt, 2));
  model.metadata = ColumnText(stmt, 3);
  model.emulator = ColumnText(stmt, 4);
  return model;
}

absl::StatusOr<std::vector<ModelRecord>> SqliteJobStore::ListModels(
    const ListCursor& after, int limit) {
  absl::MutexLock lock(&mu_);
  sqlite3_stmt* stmt = stmts_[kListModels];
  StmtReset reset(stmt);
  sqlite3_bind_int64(stmt, 1, ToMicros(after.create_time));
  BindText(stmt, 2, after.id);
  sqlite3_bind_int(stmt, 3, limit);
  std::vector<ModelRecord> models;
  int rc;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    ModelRecord model;
    model.id = ColumnText(stmt, 0);
    model.job_id = ColumnText(stmt, 1);
    model.create_time = FromMicros(sqlite3_column_int64(stmt, 2));
    model.metadata = ColumnText(stmt, 3);
    models.push_back(std::move(model));
  }
  if (rc != SQLITE_DONE) return Error("store: list models");
  return models;
}

absl::Status SqliteJobStore::DeleteModel(absl::string_view id) {
  absl::MutexLock lock(&mu_);
  sqlite3_stmt* stmt = stmts_[kDeleteModel];
  StmtReset reset(stmt);
  BindText(stmt, 1, id);
  if (sqlite3_step(stmt) != SQLITE_DONE) return Error("store: delete model");
  if (sqlite3_changes(db_) == 0) {
    return absl::NotFoundError(absl::StrCat("model ", id));
  }
  return absl::OkStatus();
}

}  // namespace roboemu::server

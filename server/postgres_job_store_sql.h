// The SQL PostgresJobStore runs: its schema migrations and statements.
// Internal to postgres_job_store.cc.
#ifndef ROBOEMU_SERVER_POSTGRES_JOB_STORE_SQL_H_
#define ROBOEMU_SERVER_POSTGRES_JOB_STORE_SQL_H_

#include <cstdint>
#include <string>

#include "absl/strings/string_view.h"

namespace roboemu::server::postgres_sql {

// pg_advisory_xact_lock key serialising schema migrations ("roboemu").
inline constexpr int64_t kMigrationLock = 0x726f626f656d75;

// Creates the table holding the schema version.
extern const char kMetaTable[];
// Migration i takes the schema from version i to i + 1
// (PostgresJobStore::kSchemaVersion of them).
extern const char* const kMigrations[];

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
  kJobAttempt,
  kAppendCurve,
  kRecordProgress,
  kReadCurve,
  kFinishJob,
  kTruncateCurve,
  kDeleteCurve,
  kInsertModel,
  kGetModel,
  kListModels,
  kDeleteModel,
  kPutCheckpoint,
  kGetCheckpoint,
  kStats,
  kClearLease,
  kClaim,
  kRenewLease,
  kLockExpired,
  kTrimExpiredCurves,
  kRequeueExpired,
  kRequestStop,
  kInsertEvents,
  kListEvents,
  kHeartbeat,
  kForgetReplicas,
  kListReplicas,
  kNumStmts
};
extern const char* const kStatements[kNumStmts];

// The NOTIFY channel of a job's curve and state: "roboemu_job_" + id.
std::string JobChannel(absl::string_view job_id);

}  // namespace roboemu::server::postgres_sql

#endif  // ROBOEMU_SERVER_POSTGRES_JOB_STORE_SQL_H_

// The SQL SqliteJobStore runs (declared in sqlite_job_store.h).
#include "server/sqlite_job_store.h"

namespace roboemu::server {

const char SqliteJobStore::kSchema[] = R"sql(
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS jobs (
  id TEXT PRIMARY KEY,
  display_name TEXT NOT NULL,
  request BLOB NOT NULL,
  state INTEGER NOT NULL,
  create_us INTEGER,
  start_us INTEGER,
  end_us INTEGER,
  error TEXT NOT NULL,
  cycles INTEGER NOT NULL,
  train_rms_pct REAL,
  test_rms_pct REAL,
  elapsed_seconds REAL,
  stop_reason INTEGER NOT NULL,
  model_id TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS jobs_by_time ON jobs (create_us DESC, id DESC);
CREATE TABLE IF NOT EXISTS curves (
  job_id TEXT NOT NULL,
  cycle INTEGER NOT NULL,
  train_rms_pct REAL,
  test_rms_pct REAL,
  learning_rate_hidden REAL,
  learning_rate_output REAL,
  elapsed_seconds REAL,
  noise_applied INTEGER NOT NULL,
  step_reversed INTEGER NOT NULL,
  PRIMARY KEY (job_id, cycle));
CREATE TABLE IF NOT EXISTS models (
  id TEXT PRIMARY KEY,
  job_id TEXT NOT NULL,
  create_us INTEGER,
  metadata BLOB NOT NULL,
  emulator TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS models_by_time ON models (create_us DESC, id DESC);
CREATE TABLE IF NOT EXISTS checkpoints (
  job_id TEXT PRIMARY KEY,
  cycle INTEGER NOT NULL,
  data BLOB NOT NULL);
)sql";

const char* const SqliteJobStore::kMigrations[] = {
    // 2: the queue state of a job.
    "ALTER TABLE jobs ADD COLUMN attempt INTEGER NOT NULL DEFAULT 0;"
    "ALTER TABLE jobs ADD COLUMN replica_id TEXT NOT NULL DEFAULT '';"
    "ALTER TABLE jobs ADD COLUMN lease_us INTEGER;"
    "ALTER TABLE jobs ADD COLUMN stop_requested INTEGER NOT NULL DEFAULT 0;"
    "CREATE INDEX jobs_by_state ON jobs (state, create_us, id);",
    // 3: a controller job's cost and validation rates per curve point.
    "ALTER TABLE curves ADD COLUMN cost REAL DEFAULT 0;"
    "ALTER TABLE curves ADD COLUMN success_rate REAL DEFAULT 0;"
    "ALTER TABLE curves ADD COLUMN collision_rate REAL DEFAULT 0;",
};

#define ROBOEMU_JOB_COLUMNS                                               \
  "id, display_name, request, state, create_us, start_us, end_us, error," \
  " cycles, train_rms_pct, test_rms_pct, elapsed_seconds, stop_reason,"   \
  " model_id, attempt, replica_id, lease_us, stop_requested"
// The fence of a write from attempt ?N: kNoAttempt, or the job is ?(N+1)
// (RUNNING) under that attempt.
#define ROBOEMU_FENCE(attempt, running) \
  "(" attempt " = 0 OR (attempt = " attempt " AND state = " running "))"
// A claimed job (?1: RUNNING) whose lease ended before ?2.
#define ROBOEMU_EXPIRED "state=?1 AND replica_id <> '' AND lease_us < ?2"

const char* const SqliteJobStore::kStatements[] = {
    "BEGIN IMMEDIATE",
    "COMMIT",
    "ROLLBACK",
    "INSERT INTO jobs (display_name, request, state, create_us, start_us,"
    " end_us, error, cycles, train_rms_pct, test_rms_pct, elapsed_seconds,"
    " stop_reason, model_id, id, attempt, replica_id, lease_us,"
    " stop_requested) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
    "UPDATE jobs SET display_name=?, request=?, state=?, create_us=?,"
    " start_us=?, end_us=?, error=?, cycles=?, train_rms_pct=?,"
    " test_rms_pct=?, elapsed_seconds=?, stop_reason=?, model_id=?"
    " WHERE id=?14 AND " ROBOEMU_FENCE("?15", "?16"),
    "SELECT " ROBOEMU_JOB_COLUMNS " FROM jobs WHERE id=?",
    "SELECT " ROBOEMU_JOB_COLUMNS
    " FROM jobs"
    " WHERE create_us < ?1 OR (create_us = ?1 AND id < ?2)"
    " ORDER BY create_us DESC, id DESC LIMIT ?3",
    "SELECT " ROBOEMU_JOB_COLUMNS
    " FROM jobs"
    " WHERE state = ?4 AND (create_us < ?1 OR (create_us = ?1 AND id < ?2))"
    " ORDER BY create_us DESC, id DESC LIMIT ?3",
    "DELETE FROM jobs WHERE id=?",
    "DELETE FROM curves WHERE job_id=?",
    "UPDATE jobs SET state=?1, end_us=?2, error=?3"
    " WHERE state=?4 AND replica_id=''",
    "SELECT 1 FROM jobs WHERE id=?",
    "INSERT INTO curves (job_id, cycle, train_rms_pct, test_rms_pct,"
    " learning_rate_hidden, learning_rate_output, elapsed_seconds,"
    " noise_applied, step_reversed, cost, success_rate, collision_rate)"
    " SELECT ?1,?2,?3,?4,?5,?6,?7,?8,?9,?12,?13,?14"
    " WHERE EXISTS (SELECT 1 FROM jobs WHERE id=?1 AND " ROBOEMU_FENCE(
        "?10", "?11") ")",
    "SELECT cycle, train_rms_pct, test_rms_pct, learning_rate_hidden,"
    " learning_rate_output, elapsed_seconds, noise_applied, step_reversed,"
    " cost, success_rate, collision_rate"
    " FROM curves WHERE job_id=? AND cycle >= ? ORDER BY cycle LIMIT ?",
    "INSERT INTO models (id, job_id, create_us, metadata, emulator)"
    " VALUES (?,?,?,?,?)",
    "SELECT id, job_id, create_us, metadata, emulator FROM models WHERE id=?",
    "SELECT id, job_id, create_us, metadata, '' FROM models"
    " WHERE create_us < ?1 OR (create_us = ?1 AND id < ?2)"
    " ORDER BY create_us DESC, id DESC LIMIT ?3",
    "DELETE FROM models WHERE id=?",
    "INSERT OR REPLACE INTO checkpoints (job_id, cycle, data)"
    " SELECT ?1, ?2, ?3 WHERE EXISTS (SELECT 1 FROM jobs WHERE id=?1 "
    "AND " ROBOEMU_FENCE("?4", "?5") ")",
    "SELECT cycle, data FROM checkpoints WHERE job_id=?",
    "DELETE FROM checkpoints WHERE job_id=?1",
    "DELETE FROM curves WHERE job_id=?1 AND cycle > ?2",
    "SELECT COUNT(*) FROM jobs",
    "SELECT COUNT(*) FROM models",
    "SELECT page_count * page_size FROM pragma_page_count(),"
    " pragma_page_size()",
    "SELECT attempt, state FROM jobs WHERE id=?1",
    "UPDATE jobs SET replica_id='', lease_us=NULL, stop_requested=0"
    " WHERE id=?1",
    // One statement, so one write lock: no two claimers get the same job.
    "UPDATE jobs SET state=?1, attempt=attempt+1, replica_id=?2, lease_us=?3,"
    " start_us=?4 WHERE id=(SELECT id FROM jobs WHERE state=?5"
    " ORDER BY create_us, id LIMIT 1) RETURNING " ROBOEMU_JOB_COLUMNS,
    "UPDATE jobs SET lease_us=?3 WHERE id=?1 AND attempt=?2 AND state=?4"
    " RETURNING stop_requested",
    // Points after the checkpoint's cycle (all without one).
    "DELETE FROM curves WHERE job_id IN (SELECT id FROM jobs "
    "WHERE " ROBOEMU_EXPIRED
    ") AND NOT EXISTS (SELECT 1 FROM checkpoints k"
    " WHERE k.job_id = curves.job_id AND k.cycle >= curves.cycle)",
    "UPDATE jobs SET state=?3, replica_id='', lease_us=NULL,"
    " cycles=COALESCE((SELECT cycle FROM checkpoints k"
    " WHERE k.job_id = jobs.id), 0) WHERE " ROBOEMU_EXPIRED,
    "UPDATE jobs SET stop_requested=1 WHERE id=?1 AND state IN (?2, ?3)",
    // State numbers as in roboemu.v1.JobState (QUEUED, RUNNING).
    "SELECT COUNT(*) FROM jobs WHERE state=1",
    "SELECT COUNT(*) FROM jobs WHERE state=2",
};
#undef ROBOEMU_EXPIRED
#undef ROBOEMU_FENCE
#undef ROBOEMU_JOB_COLUMNS

}  // namespace roboemu::server

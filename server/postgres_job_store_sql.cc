#include "server/postgres_job_store_sql.h"

#include <iterator>

#include "absl/strings/str_cat.h"
#include "server/postgres_job_store.h"

namespace roboemu::server::postgres_sql {

const char kMetaTable[] =
    "CREATE TABLE IF NOT EXISTS meta (key text PRIMARY KEY, value text NOT "
    "NULL)";

// Ids sort as bytes (COLLATE "C"), as in the other stores. A job's
// checkpoint goes with it (ON DELETE CASCADE); its curve has no foreign
// key, whose per-row check would more than double the cost of AppendCurve:
// DeleteJob deletes the points in its transaction, and AppendCurve
// share-locks the job row it checks.
const char* const kMigrations[] = {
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
  model_id text NOT NULL,
  attempt bigint NOT NULL DEFAULT 0,
  replica_id text NOT NULL DEFAULT '',
  lease_deadline timestamptz NOT NULL DEFAULT '-infinity',
  stop_requested boolean NOT NULL DEFAULT false);
CREATE INDEX jobs_by_time ON jobs (create_time DESC, id DESC);
CREATE INDEX jobs_by_state ON jobs (state, create_time, id);
CREATE TABLE curves (
  job_id text COLLATE "C" NOT NULL,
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
    // 2: a controller job's cost and validation rates per curve point.
    R"sql(
ALTER TABLE curves
  ADD COLUMN cost double precision NOT NULL DEFAULT 0,
  ADD COLUMN success_rate double precision NOT NULL DEFAULT 0,
  ADD COLUMN collision_rate double precision NOT NULL DEFAULT 0;
)sql",
    // 3: the job history and the replicas' heartbeats.
    R"sql(
CREATE TABLE job_events (
  seq bigserial PRIMARY KEY,
  job_id text COLLATE "C" NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
  time timestamptz NOT NULL,
  attempt bigint NOT NULL,
  replica_id text NOT NULL,
  kind text NOT NULL,
  detail text NOT NULL);
CREATE INDEX job_events_by_job ON job_events (job_id, seq);
CREATE TABLE replicas (
  id text COLLATE "C" PRIMARY KEY,
  heartbeat_time timestamptz NOT NULL);
)sql",
};
static_assert(std::size(kMigrations) == PostgresJobStore::kSchemaVersion);

#define ROBOEMU_JOB_COLUMNS                                              \
  "id, display_name, request, state, create_time, start_time, end_time," \
  " error, cycles, train_rms_pct, test_rms_pct, elapsed_seconds,"        \
  " stop_reason, model_id, attempt, replica_id, lease_deadline,"         \
  " stop_requested"
// The fence of a write from attempt $N: kNoAttempt, or the job is
// $(N+1) (RUNNING) under that attempt.
#define ROBOEMU_FENCE(attempt, running) \
  "(" attempt " = 0 OR (attempt = " attempt " AND state = " running "))"
// Every column of job $1 but the queue state from $2..$14, fenced.
#define ROBOEMU_UPDATE_JOB(attempt, running)                       \
  "UPDATE jobs SET display_name = $2, request = $3, state = $4,"   \
  " create_time = $5, start_time = $6, end_time = $7, error = $8," \
  " cycles = $9, train_rms_pct = $10, test_rms_pct = $11,"         \
  " elapsed_seconds = $12, stop_reason = $13, model_id = $14"      \
  " WHERE id = $1 AND " ROBOEMU_FENCE(attempt, running)
// Points of job $1 from the 11 `arrays` (bound by PointArrays in
// postgres_job_store.cc), inserted if `where` holds.
#define ROBOEMU_INSERT_POINTS(arrays, where)                           \
  "INSERT INTO curves (job_id, cycle, train_rms_pct, test_rms_pct,"    \
  " learning_rate_hidden, learning_rate_output, elapsed_seconds,"      \
  " noise_applied, step_reversed, cost, success_rate, collision_rate)" \
  " SELECT $1, p.* FROM unnest(" arrays ") AS p " where " RETURNING 1"

const char* const kStatements[] = {
    "SELECT pg_advisory_xact_lock($1)",
    "SELECT value FROM meta WHERE key = 'schema_version'",
    "INSERT INTO meta (key, value) VALUES ('schema_version', $1)"
    " ON CONFLICT (key) DO UPDATE SET value = EXCLUDED.value",
    "INSERT INTO jobs (" ROBOEMU_JOB_COLUMNS
    ") VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14,"
    " $15, $16, $17, $18)",
    ROBOEMU_UPDATE_JOB("$15", "$16"),
    "SELECT " ROBOEMU_JOB_COLUMNS " FROM jobs WHERE id = $1",
    // $4 false lists every state.
    "SELECT " ROBOEMU_JOB_COLUMNS " FROM jobs"
    " WHERE (NOT $4 OR state = $5) AND (create_time, id) < ($1, $2)"
    " ORDER BY create_time DESC, id DESC LIMIT $3",
    "DELETE FROM jobs WHERE id = $1",
    "UPDATE jobs SET state = $1, end_time = $2, error = $3"
    " WHERE state = $4 AND replica_id = ''",
    "SELECT attempt, state FROM jobs WHERE id = $1",
    // The job row is share-locked, so that a claim, requeue or other fenced
    // write of the job waits for this one (and this one re-checks after).
    // The NOTIFY on channel $4 is delivered at the insert's COMMIT.
    "WITH inserted AS (" ROBOEMU_INSERT_POINTS(
        "$5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15",
        "WHERE EXISTS (SELECT 1 FROM jobs WHERE id = $1 AND "
        ROBOEMU_FENCE("$2", "$3") " FOR SHARE)") ")"
    " SELECT (SELECT count(*) FROM inserted), pg_notify($4, '')",
    // The progress of a run in one statement: the record (fenced, which
    // locks the row as the claim and requeue do), then the points if it
    // was written, then the NOTIFY, delivered at COMMIT. Not waiting for
    // the WAL flush is safe: a later synchronous commit (checkpoint,
    // claim, requeue, finish) flushes it first, so a crash of PostgreSQL
    // loses a suffix of points that a resume from the checkpoint
    // recomputes.
    "WITH job AS (" ROBOEMU_UPDATE_JOB("$15", "$16") " RETURNING 1),"
    " inserted AS (" ROBOEMU_INSERT_POINTS(
        "$18, $19, $20, $21, $22, $23, $24, $25, $26, $27, $28",
        "WHERE EXISTS (SELECT 1 FROM job)") ")"
    " SELECT (SELECT count(*) FROM job), pg_notify($17, ''),"
    " set_config('synchronous_commit', 'off', true)",
    "SELECT cycle, train_rms_pct, test_rms_pct, learning_rate_hidden,"
    " learning_rate_output, elapsed_seconds, noise_applied, step_reversed,"
    " cost, success_rate, collision_rate"
    " FROM curves WHERE job_id = $1 AND cycle >= $2 ORDER BY cycle LIMIT $3",
    // A run's end in one statement: the record (fenced), its checkpoint
    // dropped, its model ($18: there is one) and its history event (not
    // for kNoAttempt) inserted, watchers notified at COMMIT.
    "WITH job AS (" ROBOEMU_UPDATE_JOB("$15", "$16") " RETURNING id, attempt),"
    " dropped AS (DELETE FROM checkpoints"
    " WHERE job_id IN (SELECT id FROM job)),"
    " model AS (INSERT INTO models (id, job_id, create_time, metadata,"
    " emulator) SELECT $19, $20, $21, $22, $23 FROM job WHERE $18),"
    " event AS (INSERT INTO job_events (job_id, time, attempt, replica_id,"
    " kind, detail) SELECT id, $24, attempt, '', $25, $26 FROM job"
    " WHERE $15 <> 0)"
    " SELECT (SELECT count(*) FROM job), pg_notify($17, '')",
    "DELETE FROM curves WHERE job_id = $1 AND cycle > $2",
    "DELETE FROM curves WHERE job_id = $1",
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
    " WHERE EXISTS (SELECT 1 FROM jobs WHERE id = $1 AND "
    ROBOEMU_FENCE("$4", "$5") " FOR SHARE)"
    " ON CONFLICT (job_id) DO UPDATE"
    " SET cycle = EXCLUDED.cycle, data = EXCLUDED.data",
    "SELECT cycle, data FROM checkpoints WHERE job_id = $1",
    "SELECT (SELECT count(*) FROM jobs), (SELECT count(*) FROM models),"
    " pg_total_relation_size('jobs') + pg_total_relation_size('curves') +"
    " pg_total_relation_size('models') +"
    " pg_total_relation_size('checkpoints') + pg_total_relation_size('meta')"
    " + pg_total_relation_size('job_events') +"
    " pg_total_relation_size('replicas'),"
    " (SELECT count(*) FROM jobs WHERE state = $1),"
    " (SELECT count(*) FROM jobs WHERE state = $2)",
    "UPDATE jobs SET replica_id = '', lease_deadline = '-infinity',"
    " stop_requested = false WHERE id = $1",
    // SKIP LOCKED: concurrent claimers each take a different job instead
    // of queueing behind the first one's row lock.
    // The claim and its history event in one statement.
    "WITH claimed AS (UPDATE jobs SET state = $1, attempt = attempt + 1,"
    " replica_id = $2, lease_deadline = $3, start_time = $4"
    " WHERE id = (SELECT id FROM jobs WHERE state = $5"
    " ORDER BY create_time, id LIMIT 1 FOR UPDATE SKIP LOCKED)"
    " RETURNING " ROBOEMU_JOB_COLUMNS "), event AS (INSERT INTO job_events"
    " (job_id, time, attempt, replica_id, kind, detail)"
    " SELECT id, $4, attempt, $2, $6, '' FROM claimed)"
    " SELECT " ROBOEMU_JOB_COLUMNS " FROM claimed",
    "UPDATE jobs SET lease_deadline = $3"
    " WHERE id = $1 AND attempt = $2 AND state = $4 RETURNING stop_requested",
    // Jobs being written are skipped: the next sweep takes them.
    "SELECT j.id, k.cycle FROM jobs j LEFT JOIN checkpoints k"
    " ON k.job_id = j.id WHERE j.state = $1 AND j.replica_id <> ''"
    " AND j.lease_deadline < $2 FOR UPDATE OF j SKIP LOCKED",
    // Points after the checkpoint's cycle (all without one).
    "DELETE FROM curves c WHERE c.job_id = ANY($1) AND NOT EXISTS"
    " (SELECT 1 FROM checkpoints k"
    " WHERE k.job_id = c.job_id AND k.cycle >= c.cycle)",
    "UPDATE jobs j SET state = $2, replica_id = '',"
    " lease_deadline = '-infinity', cycles = COALESCE((SELECT cycle"
    " FROM checkpoints k WHERE k.job_id = j.id), 0) WHERE j.id = ANY($1)",
    "UPDATE jobs SET stop_requested = true"
    " WHERE id = $1 AND state IN ($2, $3)",
    "INSERT INTO job_events (job_id, time, attempt, replica_id, kind, detail)"
    " SELECT j.id, $2, j.attempt, '', $3, d.detail"
    " FROM unnest($1::text[], $4::text[]) AS d (id, detail)"
    " JOIN jobs j ON j.id = d.id",
    "SELECT time, attempt, replica_id, kind, detail FROM job_events"
    " WHERE job_id = $1 ORDER BY seq",
    "INSERT INTO replicas (id, heartbeat_time) VALUES ($1, $2)"
    " ON CONFLICT (id) DO UPDATE SET heartbeat_time = EXCLUDED.heartbeat_time",
    "DELETE FROM replicas WHERE heartbeat_time < $1",
    "SELECT id, heartbeat_time FROM replicas ORDER BY id",
};
static_assert(std::size(kStatements) == kNumStmts);

#undef ROBOEMU_INSERT_POINTS
#undef ROBOEMU_UPDATE_JOB
#undef ROBOEMU_FENCE
#undef ROBOEMU_JOB_COLUMNS

std::string JobChannel(absl::string_view job_id) {
  return absl::StrCat("roboemu_job_", job_id);
}

}  // namespace roboemu::server::postgres_sql

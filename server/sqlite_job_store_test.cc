// SQLite-only behaviour of SqliteJobStore (the JobStore contract is in
// job_store_contract_test.cc).
#include "server/sqlite_job_store.h"

#include <sqlite3.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/job_records.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::MakeJob;
using ::roboemu::testing::Point;
using ::roboemu::testing::StatusIs;
using ::testing::HasSubstr;
using ::testing::SizeIs;

// Runs `sql` on the database file `path` with a connection of its own.
void ExecSql(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
}

// Each test's stores live in a scratch directory of its own.
class SqliteJobStoreTest : public ::testing::Test {
 protected:
  // Options for the store file `name` in the scratch directory.
  SqliteJobStore::Options At(const std::string& name) const {
    SqliteJobStore::Options options;
    options.path = dir_.File(name);
    return options;
  }

  // Writes the store file `name` holding one job, "job-old", as schema
  // version 2 had it (the curves without a controller's cost and rates),
  // runs `downgrade_sql` on it (which sets the version row) and opens it.
  void OpenOldStore(const std::string& name, const char* downgrade_sql,
                    std::unique_ptr<SqliteJobStore>* opened) {
    const SqliteJobStore::Options options = At(name);
    {
      auto store = SqliteJobStore::Open(options);
      ASSERT_THAT(store, IsOk());
      ASSERT_THAT((*store)->CreateJob(MakeJob("job-old", 7)), IsOk());
    }
    ExecSql(options.path,
            "ALTER TABLE curves DROP COLUMN cost;"
            "ALTER TABLE curves DROP COLUMN success_rate;"
            "ALTER TABLE curves DROP COLUMN collision_rate;");
    ExecSql(options.path, downgrade_sql);
    auto store = SqliteJobStore::Open(options);
    ASSERT_THAT(store, IsOk());
    *opened = *std::move(store);
  }

  ::roboemu::testing::TempDir dir_;
};

TEST_F(SqliteJobStoreTest, ReopenKeepsEverything) {
  const SqliteJobStore::Options options = At("jobs.db");
  {
    auto store = SqliteJobStore::Open(options);
    ASSERT_THAT(store, IsOk());
    ASSERT_THAT((*store)->CreateJob(MakeJob("job-p", 5)), IsOk());
    std::vector<CycleReport> points = {Point(1), Point(2)};
    ASSERT_THAT((*store)->AppendCurve("job-p", points), IsOk());
    ASSERT_THAT((*store)->PutModel({"model-p", "job-p", absl::FromUnixMicros(6),
                                    "meta", "emulator text"}),
                IsOk());
  }
  auto store = SqliteJobStore::Open(options);
  ASSERT_THAT(store, IsOk());
  EXPECT_EQ((*store)->GetJob("job-p")->display_name, "name of job-p");
  EXPECT_THAT(*(*store)->ReadCurve("job-p", 0, 10), SizeIs(2));
  EXPECT_EQ((*store)->GetModel("model-p")->emulator, "emulator text");
}

TEST_F(SqliteJobStoreTest, RejectsANewerSchemaVersion) {
  const SqliteJobStore::Options options = At("old.db");
  ASSERT_THAT(SqliteJobStore::Open(options), IsOk());
  ExecSql(options.path,
          "UPDATE meta SET value='99' WHERE key='schema_version'");
  EXPECT_THAT(SqliteJobStore::Open(options),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       HasSubstr("store schema version 99 is newer than this "
                                 "server's 3: upgrade roboemu-server")));
}

TEST_F(SqliteJobStoreTest, MigratesAVersion1Database) {
  std::unique_ptr<SqliteJobStore> store;
  // Back to version 1: the jobs table without the queue columns.
  ASSERT_NO_FATAL_FAILURE(
      OpenOldStore("v1.db",
                   "DROP INDEX jobs_by_state;"
                   "ALTER TABLE jobs DROP COLUMN attempt;"
                   "ALTER TABLE jobs DROP COLUMN replica_id;"
                   "ALTER TABLE jobs DROP COLUMN lease_us;"
                   "ALTER TABLE jobs DROP COLUMN stop_requested;"
                   "UPDATE meta SET value='1' WHERE key='schema_version'",
                   &store));
  auto job = store->GetJob("job-old");
  ASSERT_THAT(job, IsOk());
  EXPECT_EQ(job->display_name, "name of job-old");
  EXPECT_EQ(job->attempt, 0);
  EXPECT_EQ(job->replica_id, "");
  EXPECT_EQ(job->lease_deadline, absl::InfinitePast());
  EXPECT_FALSE(job->stop_requested);
  auto claimed = store->ClaimNextQueuedJob(
      "replica-a", absl::FromUnixSeconds(100), absl::FromUnixSeconds(50));
  ASSERT_THAT(claimed, IsOk());
  ASSERT_TRUE(claimed->has_value());
  EXPECT_EQ((*claimed)->attempt, 1);
}

TEST_F(SqliteJobStoreTest, MigratesAVersion2CurveToZeroControllerFields) {
  std::unique_ptr<SqliteJobStore> store;
  ASSERT_NO_FATAL_FAILURE(OpenOldStore(
      "v2.db",
      "INSERT INTO curves (job_id, cycle, train_rms_pct, test_rms_pct,"
      " learning_rate_hidden, learning_rate_output, elapsed_seconds,"
      " noise_applied, step_reversed)"
      " VALUES ('job-old', 1, 2.5, 3.5, 0.1, 0.1, 1.0, 0, 0);"
      "UPDATE meta SET value='2' WHERE key='schema_version'",
      &store));
  auto points = store->ReadCurve("job-old", 0, 10);
  ASSERT_THAT(points, IsOk());
  ASSERT_EQ(points->size(), 1u);
  EXPECT_EQ((*points)[0].train_rms_pct, 2.5);
  EXPECT_EQ((*points)[0].cost, 0.0);
  EXPECT_EQ((*points)[0].success_rate, 0.0);
  EXPECT_EQ((*points)[0].collision_rate, 0.0);
}

// A state or stop reason no JobState / StopReason names (a damaged row, or
// a newer server's) is DataLoss naming the job and the column.
TEST_F(SqliteJobStoreTest, AnUnknownStoredStateOrStopReasonIsDataLoss) {
  const SqliteJobStore::Options options = At("enums.db");
  {
    auto store = SqliteJobStore::Open(options);
    ASSERT_THAT(store, IsOk());
    ASSERT_THAT((*store)->CreateJob(MakeJob("job-s", 1)), IsOk());
    ASSERT_THAT((*store)->CreateJob(MakeJob("job-r", 2)), IsOk());
  }
  ExecSql(options.path,
          "UPDATE jobs SET state = 99 WHERE id = 'job-s';"
          "UPDATE jobs SET stop_reason = 77 WHERE id = 'job-r'");
  auto store = SqliteJobStore::Open(options);
  ASSERT_THAT(store, IsOk());
  EXPECT_THAT(
      (*store)->GetJob("job-s"),
      StatusIs(absl::StatusCode::kDataLoss, "store: job job-s has state 99"));
  EXPECT_THAT((*store)->GetJob("job-r"),
              StatusIs(absl::StatusCode::kDataLoss,
                       "store: job job-r has stop reason 77"));
}

TEST_F(SqliteJobStoreTest, RejectsAFileThatIsNotADatabase) {
  const SqliteJobStore::Options options = At("garbage.db");
  ::roboemu::testing::WriteFile(
      options.path,
      "this is not an SQLite database, just some text long enough "
      "to fill a header of one hundred bytes or so..................");
  ASSERT_TRUE(std::filesystem::exists(options.path));
  EXPECT_THAT(SqliteJobStore::Open(options),
              StatusIs(absl::StatusCode::kDataLoss));
}

TEST_F(SqliteJobStoreTest, OpenFailsForAnUnreachablePath) {
  SqliteJobStore::Options options;
  options.path = "/nonexistent-dir/for/sure/jobs.db";
  EXPECT_THAT(SqliteJobStore::Open(options),
              StatusIs(absl::StatusCode::kUnavailable));
}

TEST_F(SqliteJobStoreTest, StatsBytesAreTheFileAndItsWal) {
  const SqliteJobStore::Options options = At("size.db");
  auto store = SqliteJobStore::Open(options);
  ASSERT_THAT(store, IsOk());
  ASSERT_THAT((*store)->CreateJob(MakeJob("job-s", 1)), IsOk());
  auto stats = (*store)->Stats();
  ASSERT_THAT(stats, IsOk());
  std::error_code ignored;
  const auto wal = std::filesystem::file_size(options.path + "-wal", ignored);
  const int64_t expected =
      static_cast<int64_t>(std::filesystem::file_size(options.path)) +
      (ignored ? 0 : static_cast<int64_t>(wal));
  EXPECT_EQ(stats->bytes, expected);
  EXPECT_THAT((*store)->CheckIntegrity(), IsOk());
}

TEST_F(SqliteJobStoreTest, OpenErrorsNameThePath) {
  const SqliteJobStore::Options options = At("garbage2.db");
  ::roboemu::testing::WriteFile(options.path, std::string(200, 'g'));
  ASSERT_TRUE(std::filesystem::exists(options.path));
  EXPECT_THAT(SqliteJobStore::Open(options),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr(options.path)));
}

}  // namespace
}  // namespace roboemu::server

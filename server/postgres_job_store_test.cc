// PostgreSQL-only behaviour of PostgresJobStore (the JobStore contract is
// in job_store_contract_test.cc): persistence, schema versions, concurrent
// migration, the pool, reconnection and password-free errors.
#include "server/postgres_job_store.h"

#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/notification.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/postgres_connection.h"
#include "tests/testing/job_records.h"
#include "tests/testing/postgres_cluster.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::MakeJob;
using ::roboemu::testing::Point;
using ::roboemu::testing::PostgresCluster;
using ::roboemu::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::SizeIs;

absl::StatusOr<std::unique_ptr<PostgresJobStore>> OpenAt(const std::string& url,
                                                         int connections = 4) {
  PostgresJobStore::Options options;
  options.url = url;
  options.connections = connections;
  return PostgresJobStore::Open(options);
}

// One cluster for the suite, a fresh database per test.
class PostgresJobStoreTest : public ::testing::Test {
 protected:
  static void TearDownTestSuite() { cluster_.reset(); }

  void SetUp() override {
    auto url = ::roboemu::testing::CreateTestDatabase(&cluster_, "pg");
    ASSERT_THAT(url, IsOk());
    url_ = *url;
  }

  // Runs `sql` with text parameters `args` in the test's database, on a
  // connection of its own.
  absl::StatusOr<PgResult> Sql(const char* sql,
                               const std::vector<std::string>& args = {}) {
    auto connection = PgConnection::Connect(url_, "test", 10);
    if (!connection.ok()) return connection.status();
    PgParams params;
    for (const std::string& arg : args) params.Text(arg);
    return (*connection)->Execute(0, sql, params, "test query");
  }

  static std::unique_ptr<PostgresCluster> cluster_;
  std::string url_;
};

std::unique_ptr<PostgresCluster> PostgresJobStoreTest::cluster_;

TEST_F(PostgresJobStoreTest, ReopenKeepsEverything) {
  const std::string bytes("\x00\x01\xfe\xff checkpoint", 15);
  {
    auto store = OpenAt(url_);
    ASSERT_THAT(store, IsOk());
    ASSERT_THAT((*store)->CreateJob(MakeJob("job-p", 5)), IsOk());
    std::vector<CycleReport> points = {Point(1), Point(2)};
    ASSERT_THAT((*store)->AppendCurve("job-p", points), IsOk());
    ASSERT_THAT((*store)->PutCheckpoint({"job-p", 2, bytes}), IsOk());
    ASSERT_THAT(
        (*store)->PutModel({"model-p", "job-p", absl::FromUnixMicros(6),
                            std::string("\x08\x00meta", 6), "emulator text"}),
        IsOk());
  }
  auto store = OpenAt(url_);
  ASSERT_THAT(store, IsOk());
  auto job = (*store)->GetJob("job-p");
  ASSERT_THAT(job, IsOk());
  EXPECT_EQ(job->display_name, "name of job-p");
  EXPECT_EQ(job->request, std::string("\x0a\x03"
                                      "en1",
                                      5));
  EXPECT_EQ(job->create_time, absl::FromUnixMicros(5));
  EXPECT_EQ(job->end_time, absl::InfinitePast());
  auto curve = (*store)->ReadCurve("job-p", 0, 10);
  ASSERT_THAT(curve, IsOk());
  ASSERT_THAT(*curve, SizeIs(2));
  EXPECT_EQ((*curve)[1].cycle, 2);
  EXPECT_EQ((*curve)[1].train_rms_pct, 10.0 / 3);
  EXPECT_EQ((*store)->GetCheckpoint("job-p")->data, bytes);
  auto model = (*store)->GetModel("model-p");
  ASSERT_THAT(model, IsOk());
  EXPECT_EQ(model->emulator, "emulator text");
  EXPECT_EQ(model->metadata, std::string("\x08\x00meta", 6));
}

TEST_F(PostgresJobStoreTest, RefusesANewerSchemaVersion) {
  ASSERT_THAT(OpenAt(url_), IsOk());
  const int newer = PostgresJobStore::kSchemaVersion + 1;
  ASSERT_THAT(Sql("UPDATE meta SET value = $1 WHERE key = 'schema_version'",
                  {absl::StrCat(newer)}),
              IsOk());
  EXPECT_THAT(OpenAt(url_),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       HasSubstr(absl::StrCat("store schema version ", newer,
                                              " is newer than this server's ",
                                              PostgresJobStore::kSchemaVersion,
                                              ": upgrade roboemu-server"))));
  // The refusal changed nothing.
  auto version = Sql("SELECT value FROM meta WHERE key = 'schema_version'");
  ASSERT_THAT(version, IsOk());
  EXPECT_EQ(version->Bytes(0, 0), absl::StrCat(newer));
}

TEST_F(PostgresJobStoreTest, StoresOpeningAFreshDatabaseAtOnceAllSucceed) {
  constexpr int kStores = 4;
  std::vector<absl::StatusOr<std::unique_ptr<PostgresJobStore>>> stores(
      kStores);
  absl::Notification go;
  std::vector<std::thread> threads;
  for (int i = 0; i < kStores; ++i) {
    threads.emplace_back([&, i] {
      go.WaitForNotification();
      stores[i] = OpenAt(url_, 1);
    });
  }
  go.Notify();
  for (std::thread& thread : threads) thread.join();
  for (const auto& store : stores) ASSERT_THAT(store, IsOk());
  // One schema, one version row, shared by all.
  ASSERT_THAT((*stores[0])->CreateJob(MakeJob("job-shared", 1)), IsOk());
  EXPECT_EQ((*stores[kStores - 1])->GetJob("job-shared")->display_name,
            "name of job-shared");
  auto versions = Sql("SELECT value FROM meta WHERE key = 'schema_version'");
  ASSERT_THAT(versions, IsOk());
  ASSERT_EQ(versions->rows(), 1);
  EXPECT_EQ(versions->Bytes(0, 0),
            absl::StrCat(PostgresJobStore::kSchemaVersion));
}

TEST_F(PostgresJobStoreTest, AWrongPasswordFailsWithoutShowingIt) {
  const std::string wrong = "not-" + cluster_->password();
  const std::string url = cluster_->Url("postgres", wrong);
  auto store = OpenAt(url);
  EXPECT_THAT(
      store,
      StatusIs(
          absl::StatusCode::kUnavailable,
          AllOf(HasSubstr("password authentication failed"),
                HasSubstr(absl::StrCat("postgresql://postgres@127.0.0.1:",
                                       cluster_->port(), "/postgres")),
                Not(HasSubstr(wrong)), Not(HasSubstr(cluster_->password())))));
}

TEST_F(PostgresJobStoreTest, AnUnreachableServerIsUnavailable) {
  // Port 1 on loopback: nothing listens, the connection is refused.
  EXPECT_THAT(OpenAt("postgresql://someone:secret@127.0.0.1:1/db"),
              StatusIs(absl::StatusCode::kUnavailable,
                       AllOf(HasSubstr("postgresql://someone@127.0.0.1:1/db"),
                             Not(HasSubstr("secret")))));
}

TEST_F(PostgresJobStoreTest, RejectsBadOptions) {
  EXPECT_THAT(OpenAt(url_, 0),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("options.connections: must be in [1, 64], "
                                 "got 0")));
  EXPECT_THAT(OpenAt("mysql://u:pw@host/db"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("options.url"), Not(HasSubstr("pw")))));
}

TEST_F(PostgresJobStoreTest, ManyThreadsShareAFewConnections) {
  auto store = OpenAt(url_, 2);
  ASSERT_THAT(store, IsOk());
  constexpr int kThreads = 8;
  constexpr int kJobsEach = 20;
  std::vector<std::thread> threads;
  std::vector<absl::Status> errors(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kJobsEach && errors[t].ok(); ++i) {
        const std::string id = absl::StrCat("job-", t, "-", i);
        errors[t] = (*store)->CreateJob(MakeJob(id, i));
        if (errors[t].ok()) errors[t] = (*store)->GetJob(id).status();
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (const absl::Status& error : errors) EXPECT_THAT(error, IsOk());
  EXPECT_EQ((*store)->Stats()->jobs, kThreads * kJobsEach);
}

TEST_F(PostgresJobStoreTest, ReconnectsAfterTheServerDropsTheSession) {
  auto store = OpenAt(url_, 1);
  ASSERT_THAT(store, IsOk());
  ASSERT_THAT((*store)->CreateJob(MakeJob("job-1", 1)), IsOk());
  auto killed =
      Sql("SELECT pg_terminate_backend(pid) FROM pg_stat_activity"
          " WHERE datname = current_database() AND pid <> pg_backend_pid()");
  ASSERT_THAT(killed, IsOk());
  ASSERT_GE(killed->rows(), 1);
  // The call that finds the session gone fails; the next reconnects.
  EXPECT_THAT((*store)->GetJob("job-1"),
              StatusIs(absl::StatusCode::kUnavailable));
  auto job = (*store)->GetJob("job-1");
  ASSERT_THAT(job, IsOk());
  EXPECT_EQ(job->display_name, "name of job-1");
}

TEST_F(PostgresJobStoreTest, TextWithANulByteIsAnInvalidArgument) {
  auto store = OpenAt(url_);
  ASSERT_THAT(store, IsOk());
  JobRecord job = MakeJob("job-nul", 1);
  job.display_name = std::string("a\0b", 3);
  EXPECT_THAT((*store)->CreateJob(job),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT((*store)->GetJob("job-nul"),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST(PostgresClusterTest, MissingBinariesFailWithTheSetupHint) {
  PostgresCluster::Options options;
  options.bin_dir = "/nonexistent/postgresql/bin";
  PostgresCluster cluster(options);
  EXPECT_THAT(cluster.Start(),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       HasSubstr("scripts/setup.sh installs postgresql")));
}

TEST(PostgresUrlTest, RedactionDropsEveryPassword) {
  EXPECT_EQ(RedactPostgresUrl("postgresql://user:secret@db.example:5432/jobs"),
            "postgresql://user@db.example:5432/jobs");
  EXPECT_EQ(RedactPostgresUrl("postgres://user:secret@host"),
            "postgres://user@host");
  EXPECT_EQ(RedactPostgresUrl(
                "postgresql://u@h/db?sslmode=require&password=secret&x=1"),
            "postgresql://u@h/db?sslmode=require&x=1");
  EXPECT_EQ(RedactPostgresUrl("postgresql://u:a@b@h/db?PASSWORD=secret"),
            "postgresql://u@h/db");
  EXPECT_EQ(RedactPostgresUrl("postgresql://u:pa/ss@h/db"),
            "postgresql://u@h/db");
  EXPECT_EQ(RedactPostgresUrl("postgresql://host/db"), "postgresql://host/db");
  EXPECT_EQ(RedactPostgresUrl("postgresql:///db?host=/run/pg&password=x"),
            "postgresql:///db?host=/run/pg");
  EXPECT_TRUE(IsPostgresUrl("postgres://h/db"));
  EXPECT_TRUE(IsPostgresUrl("postgresql://h/db"));
  EXPECT_FALSE(IsPostgresUrl("/var/lib/roboemu/jobs.db"));
  EXPECT_FALSE(IsPostgresUrl(":memory:"));
}

}  // namespace
}  // namespace roboemu::server

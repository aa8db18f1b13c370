#include "server/job_store_factory.h"

#include <filesystem>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "gmock/gmock.h"
#include "grpcpp/client_context.h"
#include "gtest/gtest.h"
#include "roboemu/v1/trainer.grpc.pb.h"
#include "server/postgres_job_store.h"
#include "server/server.h"
#include "server/sqlite_job_store.h"
#include "tests/testing/job_records.h"
#include "tests/testing/postgres_cluster.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::MakeJob;
using ::roboemu::testing::PostgresCluster;
using ::roboemu::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(JobStoreFactoryTest, AFilePathOpensSqlite) {
  ::roboemu::testing::TempDir dir;
  const std::string path = dir.File("jobs.db");
  auto store = OpenJobStore(path);
  ASSERT_THAT(store, IsOk());
  EXPECT_NE(dynamic_cast<SqliteJobStore*>(store->get()), nullptr);
  ASSERT_THAT((*store)->CreateJob(MakeJob("job-1", 1)), IsOk());
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(StoreDisplayName(path), path);
}

TEST(JobStoreFactoryTest, MemoryOpensAPrivateSqliteDatabase) {
  auto first = OpenJobStore(":memory:");
  auto second = OpenJobStore(":memory:");
  ASSERT_THAT(first, IsOk());
  ASSERT_THAT(second, IsOk());
  EXPECT_NE(dynamic_cast<SqliteJobStore*>(first->get()), nullptr);
  ASSERT_THAT((*first)->CreateJob(MakeJob("job-1", 1)), IsOk());
  EXPECT_THAT((*second)->GetJob("job-1"),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST(JobStoreFactoryTest, APostgresUrlOpensPostgres) {
  std::unique_ptr<PostgresCluster> cluster;
  auto url = ::roboemu::testing::CreateTestDatabase(&cluster, "factory");
  ASSERT_THAT(url, IsOk());
  // Both spellings of the scheme.
  const std::string short_url =
      absl::StrReplaceAll(*url, {{"postgresql://", "postgres://"}});
  for (const std::string& db : {*url, short_url}) {
    auto store = OpenJobStore(db);
    ASSERT_THAT(store, IsOk());
    EXPECT_NE(dynamic_cast<PostgresJobStore*>(store->get()), nullptr);
  }
  auto store = OpenJobStore(*url);
  ASSERT_THAT(store, IsOk());
  ASSERT_THAT((*store)->CreateJob(MakeJob("job-pg", 1)), IsOk());
  EXPECT_EQ((*store)->GetJob("job-pg")->id, "job-pg");

  const std::string shown = StoreDisplayName(*url);
  EXPECT_THAT(shown, Not(HasSubstr(cluster->password())));
  EXPECT_EQ(shown, absl::StrCat("postgresql://postgres@127.0.0.1:",
                                cluster->port(), "/factory_1"));
  const std::string wrong = cluster->Url("factory_1", "wrong-password");
  EXPECT_THAT(
      OpenJobStore(wrong),
      StatusIs(absl::StatusCode::kUnavailable,
               AllOf(HasSubstr(shown), Not(HasSubstr("wrong-password")))));
}

TEST(JobStoreFactoryTest, TheServerRunsOnAPostgresUrl) {
  std::unique_ptr<PostgresCluster> cluster;
  auto url = ::roboemu::testing::CreateTestDatabase(&cluster, "server");
  ASSERT_THAT(url, IsOk());
  {
    auto store = OpenJobStore(*url);
    ASSERT_THAT(store, IsOk());
    ASSERT_THAT(
        (*store)->CreateJob(MakeJob("job-pg", 1, v1::JOB_STATE_SUCCEEDED)),
        IsOk());
  }
  Server::Options options;
  options.listen_address = "";
  options.store_path = *url;
  auto server = Server::Start(options);
  ASSERT_THAT(server, IsOk());
  auto trainer = v1::Trainer::NewStub((*server)->InProcessChannel());
  grpc::ClientContext get_context;
  v1::GetJobRequest request;
  request.set_job_id("job-pg");
  v1::Job job;
  ASSERT_TRUE(trainer->GetJob(&get_context, request, &job).ok());
  EXPECT_EQ(job.display_name(), "name of job-pg");
  EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED);
  grpc::ClientContext status_context;
  v1::ServerStatusResponse status;
  ASSERT_TRUE(
      trainer->ServerStatus(&status_context, v1::ServerStatusRequest(), &status)
          .ok());
  EXPECT_EQ(status.stored_jobs(), 1);
  EXPECT_GT(status.store_bytes(), 0);
  (*server)->Shutdown();
}

}  // namespace
}  // namespace roboemu::server

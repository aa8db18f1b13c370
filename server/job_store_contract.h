// The fixture of the JobStore contract suites (job_store_contract_test.cc,
// job_store_queue_contract_test.cc), each run against every
// implementation: in memory, SQLite in memory and on disk, PostgreSQL.
#ifndef ROBOEMU_SERVER_JOB_STORE_CONTRACT_H_
#define ROBOEMU_SERVER_JOB_STORE_CONTRACT_H_

#include <memory>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/in_memory_job_store.h"
#include "server/job_store.h"
#include "server/postgres_job_store.h"
#include "server/sqlite_job_store.h"
#include "tests/testing/postgres_cluster.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace roboemu::server {

// The same contract for every implementation. PostgreSQL: one cluster for
// the suite, a fresh database per test.
class JobStoreContractTest : public ::testing::TestWithParam<std::string> {
 protected:
  static void TearDownTestSuite() { cluster_.reset(); }

  void SetUp() override {
    if (GetParam() == "memory") {
      store_ = std::make_unique<InMemoryJobStore>();
    } else if (GetParam() == "postgres") {
      auto url = ::roboemu::testing::CreateTestDatabase(&cluster_, "contract");
      ASSERT_THAT(url, ::roboemu::testing::IsOk());
      PostgresJobStore::Options options;
      options.url = *url;
      auto store = PostgresJobStore::Open(options);
      ASSERT_THAT(store, ::roboemu::testing::IsOk());
      store_ = *std::move(store);
    } else {
      SqliteJobStore::Options options;
      options.path =
          GetParam() == "sqlite_memory" ? ":memory:" : dir_.File("db");
      auto store = SqliteJobStore::Open(options);
      ASSERT_THAT(store, ::roboemu::testing::IsOk());
      store_ = *std::move(store);
    }
  }

  inline static std::unique_ptr<::roboemu::testing::PostgresCluster> cluster_;
  ::roboemu::testing::TempDir dir_;
  std::unique_ptr<JobStore> store_;
};

// The stores every contract suite runs against.
#define ROBOEMU_INSTANTIATE_JOB_STORE_CONTRACT(suite)                          \
  INSTANTIATE_TEST_SUITE_P(                                                    \
      Stores, suite,                                                           \
      ::testing::Values("memory", "sqlite_memory", "sqlite_file", "postgres"), \
      [](const auto& info) { return info.param; })

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_JOB_STORE_CONTRACT_H_

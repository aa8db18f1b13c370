// Scale-out: several real roboemu-server replicas on one throwaway
// PostgreSQL database. Jobs are submitted to random replicas and one replica
// is SIGKILLed mid-run; the store's job history, curves and models must show
// that every job ran to the end exactly once.
#include <grpcpp/client_context.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "api/job_states.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"
#include "server/postgres_connection.h"
#include "server/postgres_job_store.h"
#include "tests/testing/grpc_matchers.h"
#include "tests/testing/postgres_cluster.h"
#include "tests/testing/server_process.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/trainer_calls.h"

namespace roboemu::testing {
namespace {

using server::JobEvent;
using server::JobRecord;
using server::PostgresJobStore;
using ::testing::HasSubstr;

constexpr int kReportEvery = 10;

// en1v4 with a small network: some hundred milliseconds of training.
v1::StartJobRequest SmallJob(int64_t cycles, uint64_t seed,
                             int64_t checkpoint_every) {
  v1::StartJobRequest request;
  request.set_preset("en1v4");
  request.mutable_options()->set_hidden_units(8);
  request.mutable_options()->set_training_patterns(60);
  request.mutable_options()->set_test_patterns(30);
  request.mutable_options()->set_max_cycles(cycles);
  request.mutable_options()->set_report_every(kReportEvery);
  request.mutable_options()->set_checkpoint_every(checkpoint_every);
  request.mutable_options()->set_seed(seed);
  return request;
}

// Fast leases, so a killed replica's jobs move on within seconds.
std::vector<std::string> ReplicaFlags(const std::string& id) {
  return {"--replica-id=" + id,       "--threads=1",
          "--max-running-jobs=2",     "--max-queued-jobs=1000",
          "--lease-seconds=2",        "--heartbeat-seconds=0.25",
          "--queue-poll-seconds=0.1", "--shutdown-seconds=5"};
}

class ScaleTest : public ::testing::Test {
 protected:
  static void TearDownTestSuite() { cluster_.reset(); }

  void SetUp() override {
    auto url = CreateTestDatabase(&cluster_, "scale");
    ASSERT_THAT(url, IsOk());
    url_ = *url;
    PostgresJobStore::Options options;
    options.url = url_;
    auto store = PostgresJobStore::Open(options);
    ASSERT_THAT(store, IsOk());
    store_ = *std::move(store);
  }

  void StartReplicas(int count) {
    for (int i = 0; i < count; ++i) {
      const std::string id = absl::StrCat("replica-", i);
      auto process = ServerProcess::Start(ROBOEMU_SERVER_BINARY, url_,
                                          dir_.path(), ReplicaFlags(id));
      ASSERT_THAT(process, IsOk());
      ids_.push_back(id);
      trainers_.push_back(v1::Trainer::NewStub((*process)->channel()));
      emulators_.push_back(v1::Emulators::NewStub((*process)->channel()));
      replicas_.push_back(*std::move(process));
    }
  }

  // Every job in the store, polled until all are terminal (or `timeout`).
  std::vector<JobRecord> WaitAllTerminal(absl::Duration timeout) {
    const absl::Time deadline = absl::Now() + timeout;
    while (true) {
      auto jobs = store_->ListJobs(std::nullopt, server::ListCursor(), 1000);
      EXPECT_THAT(jobs, IsOk());
      if (!jobs.ok()) return {};
      const bool done = std::all_of(
          jobs->begin(), jobs->end(),
          [](const JobRecord& job) { return api::IsTerminal(job.state); });
      if (done || absl::Now() > deadline) {
        EXPECT_TRUE(done) << "jobs still unfinished";
        return *jobs;
      }
      absl::SleepFor(absl::Milliseconds(100));
    }
  }

  // The id of a RUNNING job `replica` holds, waiting up to `timeout`.
  std::string RunningOn(const std::string& replica, absl::Duration timeout) {
    const absl::Time deadline = absl::Now() + timeout;
    while (absl::Now() < deadline) {
      auto running =
          store_->ListJobs(v1::JOB_STATE_RUNNING, server::ListCursor(), 1000);
      if (running.ok()) {
        for (const JobRecord& job : *running) {
          if (job.replica_id == replica) return job.id;
        }
      }
      absl::SleepFor(absl::Milliseconds(20));
    }
    ADD_FAILURE() << "no job running on " << replica;
    return "";
  }

  static std::unique_ptr<PostgresCluster> cluster_;
  std::string url_;
  std::unique_ptr<PostgresJobStore> store_;
  TempDir dir_;
  std::vector<std::string> ids_;
  std::vector<std::unique_ptr<ServerProcess>> replicas_;
  std::vector<std::unique_ptr<v1::Trainer::Stub>> trainers_;
  std::vector<std::unique_ptr<v1::Emulators::Stub>> emulators_;
};

std::unique_ptr<PostgresCluster> ScaleTest::cluster_;

// Checks one job's history: attempts 1..n, each claimed by one replica and
// ended (requeued or finished) before the next is claimed; exactly one
// finish, last. Returns how many attempts were requeued.
int CheckHistory(const std::string& job_id,
                 const std::vector<JobEvent>& events) {
  int requeued = 0;
  int64_t attempt = 0;
  bool open = false;  // an attempt claimed and not yet ended
  int finished = 0;
  for (const JobEvent& event : events) {
    if (event.kind == server::kJobClaimed) {
      EXPECT_FALSE(open) << job_id << ": attempt " << event.attempt
                         << " claimed while attempt " << attempt << " ran";
      EXPECT_EQ(event.attempt, attempt + 1) << job_id;
      EXPECT_FALSE(event.replica_id.empty()) << job_id;
      attempt = event.attempt;
      open = true;
    } else {
      EXPECT_TRUE(open) << job_id << ": " << event.kind << " unclaimed";
      EXPECT_EQ(event.attempt, attempt) << job_id << ": " << event.kind;
      open = false;
      if (event.kind == server::kJobRequeued) ++requeued;
      if (event.kind == server::kJobFinished) ++finished;
    }
  }
  EXPECT_EQ(finished, 1) << job_id << " finished " << finished << " times";
  EXPECT_FALSE(events.empty() || events.back().kind != server::kJobFinished)
      << job_id << ": the last event is not its finish";
  return requeued;
}

TEST_F(ScaleTest, KilledReplicaLosesNoJobAndNoPoint) {
  ASSERT_NO_FATAL_FAILURE(StartReplicas(3));
  constexpr int kJobs = 60;
  constexpr int64_t kCycles = 400;
  std::mt19937 rng(12);
  std::map<std::string, int64_t> checkpointed;  // id -> checkpoint_every
  for (int i = 0; i < kJobs; ++i) {
    // Every other job checkpoints: a takeover resumes those and restarts
    // the rest from cycle 0.
    const int64_t every = i % 2 == 0 ? 100 : 0;
    const std::string id = StartJob(trainers_[rng() % trainers_.size()].get(),
                                    SmallJob(kCycles, i + 1, every));
    ASSERT_FALSE(id.empty());
    checkpointed[id] = every;
  }
  // Kill replica 0 while it trains a job.
  ASSERT_FALSE(RunningOn(ids_[0], absl::Seconds(60)).empty());
  replicas_[0]->Kill();
  const std::vector<JobRecord> jobs = WaitAllTerminal(absl::Seconds(240));
  ASSERT_EQ(jobs.size(), static_cast<size_t>(kJobs));

  int requeued = 0;
  std::vector<std::string> models;
  for (const JobRecord& job : jobs) {
    EXPECT_EQ(job.state, v1::JOB_STATE_SUCCEEDED) << job.id << job.error;
    EXPECT_EQ(job.cycles, kCycles) << job.id;
    auto events = store_->ListJobEvents(job.id);
    ASSERT_THAT(events, IsOk());
    const int job_requeued = CheckHistory(job.id, *events);
    requeued += job_requeued;
    for (const JobEvent& event : *events) {
      if (event.kind != server::kJobRequeued) continue;
      // A checkpointing job killed before its first checkpoint restarts
      // from cycle 0 too; one that never checkpoints always does. One
      // killed after its last checkpoint (cycle 400, before the finish)
      // resumes there.
      if (checkpointed[job.id] > 0 &&
          absl::StrContains(event.detail, "from checkpoint")) {
        EXPECT_THAT(event.detail,
                    ::testing::MatchesRegex(
                        "lease expired: resumes from checkpoint cycle [1-4]00"
                        ".*"))
            << job.id;
      } else {
        EXPECT_THAT(event.detail,
                    HasSubstr("no checkpoint, restarts from cycle 0"))
            << job.id;
      }
    }
    // Every point once, in order: cycles 10, 20, ... 400.
    auto curve = store_->ReadCurve(job.id, 0, 100000);
    ASSERT_THAT(curve, IsOk());
    ASSERT_EQ(curve->size(), static_cast<size_t>(kCycles / kReportEvery))
        << job.id;
    for (size_t i = 0; i < curve->size(); ++i) {
      EXPECT_EQ((*curve)[i].cycle, static_cast<int64_t>(i + 1) * kReportEvery)
          << job.id;
    }
    EXPECT_FALSE(job.model_id.empty()) << job.id;
    models.push_back(job.model_id);
  }
  // The kill interrupted at least the job it was running.
  EXPECT_GE(requeued, 1);

  // A survivor sees the cluster: once the killed replica's heartbeat is
  // older than the lease, only the two survivors, and nothing left to run.
  for (size_t r = 1; r < trainers_.size(); ++r) {
    v1::ServerStatusResponse status;
    const absl::Time deadline = absl::Now() + absl::Seconds(10);
    do {
      grpc::ClientContext context;
      ASSERT_THAT(Rpc(trainers_[r]->ServerStatus(
                      &context, v1::ServerStatusRequest(), &status)),
                  IsOk());
      if (status.alive_replicas_size() == 2) break;
      absl::SleepFor(absl::Milliseconds(100));
    } while (absl::Now() < deadline);
    EXPECT_EQ(status.replica_id(), ids_[r]);
    EXPECT_THAT(status.alive_replicas(),
                ::testing::UnorderedElementsAre(ids_[1], ids_[2]));
    EXPECT_EQ(status.cluster_queued_jobs(), 0);
    EXPECT_EQ(status.cluster_running_jobs(), 0);
  }

  // Every model answers the same on every surviving replica.
  v1::QueryRequest query;
  for (int i = 0; i < 5; ++i) {
    v1::Row* row = query.add_inputs();
    row->add_values(1.0 + i);
    row->add_values(0.5 + 0.7 * i);
    row->add_values(-2.0 + 0.9 * i);
  }
  for (const std::string& model : models) {
    query.set_model_id(model);
    std::string first;
    for (size_t r = 1; r < emulators_.size(); ++r) {
      v1::QueryResponse response;
      grpc::ClientContext context;
      ASSERT_THAT(Rpc(emulators_[r]->Query(&context, query, &response)), IsOk())
          << model << " on " << ids_[r];
      ASSERT_EQ(response.outputs_size(), query.inputs_size());
      if (r == 1) {
        first = response.SerializeAsString();
      } else {
        EXPECT_EQ(response.SerializeAsString(), first) << model;
      }
    }
  }
}

TEST_F(ScaleTest, WatchAndStopReachTheReplicaThatTrains) {
  ASSERT_NO_FATAL_FAILURE(StartReplicas(2));
  // Long enough to stop it by hand (and within the server's 100000 curve
  // points per job).
  const std::string id = StartJob(trainers_[0].get(), SmallJob(900000, 3, 0));
  ASSERT_FALSE(id.empty());
  std::string owner;
  for (int attempt = 0; attempt < 500 && owner.empty(); ++attempt) {
    auto job = store_->GetJob(id);
    ASSERT_THAT(job, IsOk());
    owner = job->replica_id;
    if (owner.empty()) absl::SleepFor(absl::Milliseconds(20));
  }
  ASSERT_FALSE(owner.empty());
  // Watch and stop through the other replica.
  const size_t other = owner == ids_[0] ? 1 : 0;
  v1::Job final_job;
  std::vector<v1::CurvePoint> points;
  std::thread watcher([&] {
    points =
        Watch(trainers_[other].get(), id, 0, &final_job, absl::Seconds(60));
  });
  // Let some points through the watcher first.
  absl::SleepFor(absl::Seconds(2));
  const v1::Job asked = StopJob(trainers_[other].get(), id);
  EXPECT_TRUE(asked.state() == v1::JOB_STATE_RUNNING ||
              asked.state() == v1::JOB_STATE_STOPPED);
  watcher.join();
  EXPECT_EQ(final_job.state(), v1::JOB_STATE_STOPPED);
  EXPECT_THAT(final_job.error(), HasSubstr("stopped on request"));
  EXPECT_FALSE(final_job.model_id().empty());
  // The watcher saw every stored point once, in order, up to the last.
  auto stored = store_->ReadCurve(id, 0, 10000000);
  ASSERT_THAT(stored, IsOk());
  ASSERT_GT(points.size(), 10u);
  ASSERT_EQ(points.size(), stored->size());
  for (size_t i = 0; i < points.size(); ++i) {
    // Every report_every cycles, and the cycle it stopped at last.
    if (i + 1 < points.size()) {
      EXPECT_EQ(points[i].cycle(), static_cast<int64_t>(i + 1) * kReportEvery);
    } else {
      EXPECT_GT(points[i].cycle(), static_cast<int64_t>(i) * kReportEvery);
      EXPECT_LE(points[i].cycle(), static_cast<int64_t>(i + 1) * kReportEvery);
    }
    EXPECT_EQ(points[i].cycle(), (*stored)[i].cycle);
  }
}

TEST_F(ScaleTest, ReplicaRefusesADatabaseOfANewerSchema) {
  {
    auto connection = server::PgConnection::Connect(url_, "test", 10);
    ASSERT_THAT(connection, IsOk());
    server::PgParams params;
    params.Text(absl::StrCat(PostgresJobStore::kSchemaVersion + 1));
    ASSERT_THAT((*connection)
                    ->Execute(0,
                              "UPDATE meta SET value = $1 WHERE key = "
                              "'schema_version'",
                              params, "test")
                    .status(),
                IsOk());
  }
  const std::string log = dir_.File("refused.log");
  const std::string command =
      absl::StrCat(ROBOEMU_SERVER_BINARY, " --listen=127.0.0.1:0 --db='", url_,
                   "' 2> ", log);
  const int status = std::system(command.c_str());
  EXPECT_NE(status, 0);
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_THAT(
      text.str(),
      HasSubstr(absl::StrCat(
          "store schema version ", PostgresJobStore::kSchemaVersion + 1,
          " is newer than this server's ", PostgresJobStore::kSchemaVersion,
          ": upgrade roboemu-server")));
  // The message names the store without its password.
  EXPECT_THAT(text.str(), ::testing::Not(HasSubstr(cluster_->password())));
}

}  // namespace
}  // namespace roboemu::testing

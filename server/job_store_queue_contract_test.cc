// The JobStore contract for the queue: claims, leases, fencing by attempt,
// stop requests, job history and replicas, against every implementation
// (server/job_store_contract.h).
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/notification.h"
#include "absl/time/time.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/job_store_contract.h"
#include "tests/testing/job_records.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::MakeJob;
using ::roboemu::testing::Point;
using ::roboemu::testing::PostgresCluster;
using ::roboemu::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::SizeIs;

// Times of the queue tests: seconds after an arbitrary start.
absl::Time At(int seconds) { return absl::FromUnixSeconds(1000 + seconds); }

TEST_P(JobStoreContractTest, CreateStoresTheQueueStateAndUpdateKeepsIt) {
  JobRecord job = MakeJob("job-q", 1, v1::JOB_STATE_RUNNING);
  job.attempt = 3;
  job.replica_id = "replica-x";
  job.lease_deadline = At(60);
  job.stop_requested = true;
  ASSERT_THAT(store_->CreateJob(job), IsOk());
  JobRecord update = MakeJob("job-q", 1, v1::JOB_STATE_RUNNING);
  update.cycles = 9;
  ASSERT_THAT(store_->UpdateJob(update), IsOk());
  auto got = store_->GetJob("job-q");
  ASSERT_THAT(got, IsOk());
  EXPECT_EQ(got->cycles, 9);
  EXPECT_EQ(got->attempt, 3);
  EXPECT_EQ(got->replica_id, "replica-x");
  EXPECT_EQ(got->lease_deadline, At(60));
  EXPECT_TRUE(got->stop_requested);
}

TEST_P(JobStoreContractTest, ClaimTakesTheOldestQueuedJob) {
  ASSERT_THAT(store_->CreateJob(MakeJob("job-c", 300)), IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("job-a", 100)), IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("job-b", 200)), IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("job-r", 50, v1::JOB_STATE_RUNNING)),
              IsOk());
  EXPECT_THAT(
      store_->ClaimNextQueuedJob("", At(10), At(0)),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("replica_id")));
  std::vector<std::string> order;
  for (int i = 0; i < 3; ++i) {
    auto claimed = store_->ClaimNextQueuedJob("replica-1", At(10 + i), At(i));
    ASSERT_THAT(claimed, IsOk());
    ASSERT_TRUE(claimed->has_value());
    const JobRecord& job = **claimed;
    order.push_back(job.id);
    EXPECT_EQ(job.state, v1::JOB_STATE_RUNNING);
    EXPECT_EQ(job.attempt, 1);
    EXPECT_EQ(job.replica_id, "replica-1");
    EXPECT_EQ(job.lease_deadline, At(10 + i));
    EXPECT_EQ(job.start_time, At(i));
    EXPECT_EQ(job.display_name, "name of " + job.id);
  }
  EXPECT_THAT(order, ElementsAre("job-a", "job-b", "job-c"));
  auto none = store_->ClaimNextQueuedJob("replica-1", At(10), At(0));
  ASSERT_THAT(none, IsOk());
  EXPECT_FALSE(none->has_value());
  auto stored = store_->GetJob("job-b");
  ASSERT_THAT(stored, IsOk());
  EXPECT_EQ(stored->state, v1::JOB_STATE_RUNNING);
  EXPECT_EQ(stored->attempt, 1);
  EXPECT_EQ(stored->replica_id, "replica-1");
  EXPECT_EQ(stored->lease_deadline, At(11));
}

TEST_P(JobStoreContractTest, ConcurrentClaimersNeverGetTheSameJob) {
  constexpr int kJobs = 200;
  constexpr int kThreads = 8;
  constexpr int kClaimsEach = 50;
  for (int i = 0; i < kJobs; ++i) {
    ASSERT_THAT(store_->CreateJob(MakeJob(absl::StrCat("job-", i), i)), IsOk());
  }
  std::vector<std::vector<std::string>> claimed(kThreads);
  std::vector<absl::Status> errors(kThreads);
  absl::Notification go;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      const std::string replica = absl::StrCat("replica-", t);
      go.WaitForNotification();
      for (int i = 0; i < kClaimsEach; ++i) {
        auto job = store_->ClaimNextQueuedJob(replica, At(60), At(0));
        if (!job.ok()) {
          errors[t] = job.status();
          return;
        }
        if (job->has_value()) {
          EXPECT_EQ((*job)->attempt, 1);
          EXPECT_EQ((*job)->replica_id, replica);
          claimed[t].push_back((*job)->id);
        }
      }
    });
  }
  go.Notify();
  for (std::thread& thread : threads) thread.join();
  std::map<std::string, int> claims;
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_THAT(errors[t], IsOk());
    for (const std::string& id : claimed[t]) ++claims[id];
  }
  // 400 claims on 200 jobs: every job exactly once.
  EXPECT_EQ(claims.size(), static_cast<size_t>(kJobs));
  for (const auto& [id, count] : claims) EXPECT_EQ(count, 1) << id;
  auto queued = store_->ListJobs(v1::JOB_STATE_QUEUED, ListCursor(), 10);
  ASSERT_THAT(queued, IsOk());
  EXPECT_THAT(*queued, SizeIs(0));
}

TEST_P(JobStoreContractTest, AStaleAttemptCannotWrite) {
  ASSERT_THAT(store_->CreateJob(MakeJob("job-s", 1)), IsOk());
  auto first = store_->ClaimNextQueuedJob("replica-1", At(10), At(0));
  ASSERT_THAT(first, IsOk());
  ASSERT_TRUE(first->has_value());
  ASSERT_EQ((*first)->attempt, 1);
  std::vector<CycleReport> early = {Point(1), Point(2)};
  ASSERT_THAT(store_->AppendCurve("job-s", early, 1), IsOk());
  ASSERT_THAT(store_->PutCheckpoint({"job-s", 2, "at two"}, 1), IsOk());
  JobRecord progress = **first;
  progress.cycles = 2;
  ASSERT_THAT(store_->UpdateJob(progress, 1), IsOk());
  // Attempts that never ran this job.
  std::vector<CycleReport> late = {Point(3)};
  EXPECT_THAT(store_->AppendCurve("job-s", late, 2),
              StatusIs(absl::StatusCode::kFailedPrecondition));
  EXPECT_THAT(store_->AppendCurve("job-s", late, -1),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(store_->AppendCurve("job-unknown", late, 1),
              StatusIs(absl::StatusCode::kNotFound));

  // The lease runs out; replica 2 takes the job over.
  auto requeued = store_->RequeueExpiredLeases(At(11));
  ASSERT_THAT(requeued, IsOk());
  ASSERT_EQ(*requeued, 1);
  auto second = store_->ClaimNextQueuedJob("replica-2", At(30), At(12));
  ASSERT_THAT(second, IsOk());
  ASSERT_TRUE(second->has_value());
  ASSERT_EQ((*second)->attempt, 2);

  // Replica 1 does not know yet: none of its writes lands.
  EXPECT_THAT(
      store_->AppendCurve("job-s", late, 1),
      StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("attempt 1")));
  EXPECT_THAT(store_->PutCheckpoint({"job-s", 3, "stale"}, 1),
              StatusIs(absl::StatusCode::kFailedPrecondition));
  JobRecord stale = progress;
  stale.state = v1::JOB_STATE_SUCCEEDED;
  stale.cycles = 3;
  stale.model_id = "model-stale";
  EXPECT_THAT(store_->UpdateJob(stale, 1),
              StatusIs(absl::StatusCode::kFailedPrecondition));
  ModelRecord model{"model-stale", "job-s", At(13), "meta", "text"};
  EXPECT_THAT(store_->FinishJob(stale, &model, 1),
              StatusIs(absl::StatusCode::kFailedPrecondition));
  EXPECT_THAT(store_->RenewLease("job-s", 1, At(40)),
              StatusIs(absl::StatusCode::kFailedPrecondition));
  auto job = store_->GetJob("job-s");
  ASSERT_THAT(job, IsOk());
  EXPECT_EQ(job->state, v1::JOB_STATE_RUNNING);
  EXPECT_EQ(job->cycles, 2);
  EXPECT_EQ(job->replica_id, "replica-2");
  EXPECT_EQ(job->lease_deadline, At(30));
  auto curve = store_->ReadCurve("job-s", 0, 10);
  ASSERT_THAT(curve, IsOk());
  EXPECT_THAT(*curve, SizeIs(2));
  EXPECT_EQ(store_->GetCheckpoint("job-s")->data, "at two");
  EXPECT_THAT(store_->GetModel("model-stale"),
              StatusIs(absl::StatusCode::kNotFound));

  // The current attempt writes.
  EXPECT_THAT(store_->AppendCurve("job-s", late, 2), IsOk());
  EXPECT_THAT(store_->PutCheckpoint({"job-s", 3, "at three"}, 2), IsOk());
  EXPECT_THAT(store_->RenewLease("job-s", 2, At(50)), IsOk());
  stale.model_id = "model-2";
  model.id = "model-2";
  EXPECT_THAT(store_->FinishJob(stale, &model, 2), IsOk());
  EXPECT_EQ(store_->GetJob("job-s")->state, v1::JOB_STATE_SUCCEEDED);
  // Finished: even the last attempt no longer writes.
  EXPECT_THAT(store_->AppendCurve("job-s", late, 2),
              StatusIs(absl::StatusCode::kFailedPrecondition));
}

TEST_P(JobStoreContractTest, RecordProgressWritesPointsAndRecordOrNeither) {
  ASSERT_THAT(store_->CreateJob(MakeJob("job-p", 1)), IsOk());
  auto claimed = store_->ClaimNextQueuedJob("replica-1", At(10), At(0));
  ASSERT_THAT(claimed, IsOk());
  ASSERT_TRUE(claimed->has_value());
  JobRecord progress = **claimed;
  progress.cycles = 2;
  progress.train_rms_pct = 12.5;
  std::vector<CycleReport> first = {Point(1), Point(2)};
  ASSERT_THAT(store_->RecordProgress(progress, first, 1), IsOk());
  // No points: the record alone.
  progress.cycles = 3;
  ASSERT_THAT(store_->RecordProgress(progress, {}, 1), IsOk());
  auto job = store_->GetJob("job-p");
  ASSERT_THAT(job, IsOk());
  EXPECT_EQ(job->cycles, 3);
  EXPECT_EQ(job->train_rms_pct, 12.5);
  EXPECT_EQ(job->state, v1::JOB_STATE_RUNNING);
  EXPECT_EQ(job->replica_id, "replica-1");
  EXPECT_THAT(testing::StoredCycles(store_.get(), "job-p"), ElementsAre(1, 2));

  // A stale attempt writes neither the points nor the record.
  std::vector<CycleReport> late = {Point(4)};
  progress.cycles = 4;
  EXPECT_THAT(store_->RecordProgress(progress, late, 2),
              StatusIs(absl::StatusCode::kFailedPrecondition));
  JobRecord unknown = progress;
  unknown.id = "job-unknown";
  EXPECT_THAT(store_->RecordProgress(unknown, late, 1),
              StatusIs(absl::StatusCode::kNotFound));
  EXPECT_EQ(store_->GetJob("job-p")->cycles, 3);
  EXPECT_THAT(testing::StoredCycles(store_.get(), "job-p"), ElementsAre(1, 2));
}

TEST_P(JobStoreContractTest, AnExpiredLeaseIsRequeuedAndReclaimed) {
  ASSERT_THAT(store_->CreateJob(MakeJob("job-e", 1)), IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("job-n", 2)), IsOk());
  // Running without a claim: no lease to expire.
  ASSERT_THAT(store_->CreateJob(MakeJob("job-u", 3, v1::JOB_STATE_RUNNING)),
              IsOk());
  ASSERT_THAT(store_->ClaimNextQueuedJob("replica-1", At(10), At(0)), IsOk());
  ASSERT_THAT(store_->ClaimNextQueuedJob("replica-1", At(10), At(0)), IsOk());
  std::vector<CycleReport> points = {Point(1), Point(2), Point(3), Point(4)};
  ASSERT_THAT(store_->AppendCurve("job-e", points, 1), IsOk());
  ASSERT_THAT(store_->AppendCurve("job-n", points, 1), IsOk());
  ASSERT_THAT(store_->PutCheckpoint({"job-e", 2, "at two"}, 1), IsOk());

  EXPECT_EQ(*store_->RequeueExpiredLeases(At(5)), 0);
  auto stop = store_->RenewLease("job-e", 1, At(20));
  ASSERT_THAT(stop, IsOk());
  EXPECT_FALSE(*stop);
  // job-n's lease ended at 10, job-e's now at 20.
  EXPECT_EQ(*store_->RequeueExpiredLeases(At(15)), 1);
  EXPECT_EQ(store_->GetJob("job-n")->state, v1::JOB_STATE_QUEUED);
  EXPECT_EQ(store_->GetJob("job-e")->state, v1::JOB_STATE_RUNNING);
  EXPECT_EQ(*store_->RequeueExpiredLeases(At(25)), 1);

  auto job = store_->GetJob("job-e");
  ASSERT_THAT(job, IsOk());
  EXPECT_EQ(job->state, v1::JOB_STATE_QUEUED);
  EXPECT_EQ(job->attempt, 1);
  EXPECT_EQ(job->replica_id, "");
  EXPECT_EQ(job->lease_deadline, absl::InfinitePast());
  EXPECT_EQ(job->cycles, 2);
  EXPECT_EQ(store_->GetJob("job-u")->state, v1::JOB_STATE_RUNNING);
  // Resumable from its checkpoint: the curve stops there.
  auto curve = store_->ReadCurve("job-e", 0, 10);
  ASSERT_THAT(curve, IsOk());
  ASSERT_THAT(*curve, SizeIs(2));
  EXPECT_EQ((*curve)[1].cycle, 2);
  EXPECT_EQ(store_->GetCheckpoint("job-e")->cycle, 2);
  // Without a checkpoint it starts over.
  EXPECT_EQ(store_->GetJob("job-n")->cycles, 0);
  EXPECT_THAT(*store_->ReadCurve("job-n", 0, 10), SizeIs(0));

  // Oldest first: job-e, at attempt 2, by another replica.
  auto reclaimed = store_->ClaimNextQueuedJob("replica-2", At(40), At(26));
  ASSERT_THAT(reclaimed, IsOk());
  ASSERT_TRUE(reclaimed->has_value());
  EXPECT_EQ((*reclaimed)->id, "job-e");
  EXPECT_EQ((*reclaimed)->attempt, 2);
  EXPECT_EQ((*reclaimed)->replica_id, "replica-2");
  std::vector<CycleReport> resumed = {Point(3)};
  EXPECT_THAT(store_->AppendCurve("job-e", resumed, 2), IsOk());
  EXPECT_THAT(*store_->ReadCurve("job-e", 0, 10), SizeIs(3));
}

TEST_P(JobStoreContractTest, RenewLeaseReportsAStopRequest) {
  ASSERT_THAT(store_->CreateJob(MakeJob("job-1", 1)), IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("job-2", 2)), IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("job-d", 3, v1::JOB_STATE_SUCCEEDED)),
              IsOk());
  // Asked while queued: the claimer learns it at once.
  ASSERT_THAT(store_->RequestStop("job-1"), IsOk());
  auto claimed = store_->ClaimNextQueuedJob("replica-1", At(10), At(0));
  ASSERT_THAT(claimed, IsOk());
  ASSERT_TRUE(claimed->has_value());
  EXPECT_TRUE((*claimed)->stop_requested);
  EXPECT_EQ(*store_->RenewLease("job-1", 1, At(20)), true);

  ASSERT_THAT(store_->ClaimNextQueuedJob("replica-1", At(10), At(0)), IsOk());
  EXPECT_EQ(*store_->RenewLease("job-2", 1, At(20)), false);
  ASSERT_THAT(store_->RequestStop("job-2"), IsOk());
  EXPECT_EQ(*store_->RenewLease("job-2", 1, At(30)), true);
  EXPECT_TRUE(store_->GetJob("job-2")->stop_requested);

  EXPECT_THAT(store_->RequestStop("job-d"),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       HasSubstr("JOB_STATE_SUCCEEDED")));
  EXPECT_THAT(store_->RequestStop("job-x"),
              StatusIs(absl::StatusCode::kNotFound));
  EXPECT_THAT(store_->RenewLease("job-x", 1, At(30)),
              StatusIs(absl::StatusCode::kNotFound));
  EXPECT_THAT(store_->RenewLease("job-2", 0, At(30)),
              StatusIs(absl::StatusCode::kInvalidArgument));

  // A resume starts afresh: no replica, no lease, no stop request.
  JobRecord interrupted = MakeJob("job-2", 2, v1::JOB_STATE_INTERRUPTED);
  ASSERT_THAT(store_->UpdateJob(interrupted), IsOk());
  ASSERT_THAT(store_->ResumeJob(MakeJob("job-2", 2), 0), IsOk());
  auto resumed = store_->GetJob("job-2");
  ASSERT_THAT(resumed, IsOk());
  EXPECT_FALSE(resumed->stop_requested);
  EXPECT_EQ(resumed->replica_id, "");
  EXPECT_EQ(resumed->lease_deadline, absl::InfinitePast());
  EXPECT_EQ(resumed->attempt, 1);
}

// SQLite is a single process's store: it keeps neither history nor
// replicas, and says so.
bool KeepsHistoryAndReplicas(const std::string& kind) {
  return kind == "memory" || kind == "postgres";
}

TEST_P(JobStoreContractTest, HistoryRecordsEachClaimRequeueAndTheFinish) {
  ASSERT_THAT(store_->CreateJob(MakeJob("job-h", 1)), IsOk());
  if (!KeepsHistoryAndReplicas(GetParam())) {
    EXPECT_THAT(store_->ListJobEvents("job-h"),
                StatusIs(absl::StatusCode::kUnimplemented));
    return;
  }
  EXPECT_THAT(*store_->ListJobEvents("job-h"), SizeIs(0));
  EXPECT_THAT(store_->ListJobEvents("nope"),
              StatusIs(absl::StatusCode::kNotFound));
  // Attempt 1 dies without a checkpoint, attempt 2 after one at cycle 5,
  // attempt 3 finishes.
  ASSERT_THAT(store_->ClaimNextQueuedJob("replica-1", At(10), At(1)), IsOk());
  EXPECT_EQ(*store_->RequeueExpiredLeases(At(11)), 1);
  ASSERT_THAT(store_->ClaimNextQueuedJob("replica-2", At(20), At(12)), IsOk());
  ASSERT_THAT(store_->PutCheckpoint({"job-h", 5, "five"}, 2), IsOk());
  EXPECT_EQ(*store_->RequeueExpiredLeases(At(21)), 1);
  auto third = store_->ClaimNextQueuedJob("replica-3", At(30), At(22));
  ASSERT_THAT(third, IsOk());
  ASSERT_TRUE(third->has_value());
  JobRecord done = **third;
  done.state = v1::JOB_STATE_SUCCEEDED;
  ASSERT_THAT(store_->FinishJob(done, nullptr, 3), IsOk());

  auto events = store_->ListJobEvents("job-h");
  ASSERT_THAT(events, IsOk());
  ASSERT_THAT(*events, SizeIs(6));
  const std::vector<std::vector<std::string>> expected = {
      {"1", "replica-1", kJobClaimed, ""},
      {"1", "", kJobRequeued,
       "lease expired: no checkpoint, restarts from cycle 0 with its curve "
       "reset"},
      {"2", "replica-2", kJobClaimed, ""},
      {"2", "", kJobRequeued, "lease expired: resumes from checkpoint cycle 5"},
      {"3", "replica-3", kJobClaimed, ""},
      {"3", "", kJobFinished, "JOB_STATE_SUCCEEDED"}};
  for (size_t i = 0; i < expected.size(); ++i) {
    const JobEvent& event = (*events)[i];
    EXPECT_EQ(
        std::vector<std::string>({absl::StrCat(event.attempt), event.replica_id,
                                  event.kind, event.detail}),
        expected[i])
        << "event " << i;
  }
  EXPECT_EQ((*events)[0].time, At(1));
  EXPECT_EQ((*events)[1].time, At(11));
  // An unfenced finish (an operator's) is no attempt's: no event.
  ASSERT_THAT(store_->FinishJob(done, nullptr), IsOk());
  EXPECT_THAT(*store_->ListJobEvents("job-h"), SizeIs(6));
  ASSERT_THAT(store_->DeleteJob("job-h"), IsOk());
  EXPECT_THAT(store_->ListJobEvents("job-h"),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_P(JobStoreContractTest, HeartbeatsListReplicasAndForgetSilentOnes) {
  if (!KeepsHistoryAndReplicas(GetParam())) {
    EXPECT_THAT(store_->Heartbeat("replica-1", At(1), At(0)),
                StatusIs(absl::StatusCode::kUnimplemented));
    EXPECT_THAT(store_->ListReplicas(),
                StatusIs(absl::StatusCode::kUnimplemented));
    return;
  }
  ASSERT_THAT(store_->Heartbeat("replica-b", At(1), At(0)), IsOk());
  ASSERT_THAT(store_->Heartbeat("replica-a", At(2), At(0)), IsOk());
  ASSERT_THAT(store_->Heartbeat("replica-b", At(3), At(0)), IsOk());
  auto replicas = store_->ListReplicas();
  ASSERT_THAT(replicas, IsOk());
  ASSERT_THAT(*replicas, SizeIs(2));
  EXPECT_EQ((*replicas)[0].id, "replica-a");
  EXPECT_EQ((*replicas)[0].heartbeat_time, At(2));
  EXPECT_EQ((*replicas)[1].id, "replica-b");
  EXPECT_EQ((*replicas)[1].heartbeat_time, At(3));
  // replica-a is silent since 2, before 3: forgotten.
  ASSERT_THAT(store_->Heartbeat("replica-b", At(9), At(3)), IsOk());
  replicas = store_->ListReplicas();
  ASSERT_THAT(replicas, IsOk());
  ASSERT_THAT(*replicas, SizeIs(1));
  EXPECT_EQ((*replicas)[0].id, "replica-b");
  EXPECT_THAT(store_->Heartbeat("", At(9), At(0)),
              StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST_P(JobStoreContractTest, StatsCountQueuedAndRunningJobs) {
  ASSERT_THAT(store_->CreateJob(MakeJob("job-1", 1)), IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("job-2", 2)), IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("job-3", 3, v1::JOB_STATE_FAILED)),
              IsOk());
  ASSERT_THAT(store_->ClaimNextQueuedJob("replica-1", At(10), At(0)), IsOk());
  auto stats = store_->Stats();
  ASSERT_THAT(stats, IsOk());
  EXPECT_EQ(stats->jobs, 3);
  EXPECT_EQ(stats->queued_jobs, 1);
  EXPECT_EQ(stats->running_jobs, 1);
}

ROBOEMU_INSTANTIATE_JOB_STORE_CONTRACT(JobStoreContractTest);

}  // namespace
}  // namespace roboemu::server

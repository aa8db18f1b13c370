// The JobStore contract for records: jobs, curves, models, checkpoints and
// resume, against every implementation (server/job_store_contract.h).
#include "server/job_store_contract.h"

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

TEST_P(JobStoreContractTest, CreateGetUpdateRoundTrips) {
  JobRecord job = MakeJob("job-a", 1000);
  ASSERT_THAT(store_->CreateJob(job), IsOk());
  EXPECT_THAT(store_->CreateJob(job),
              StatusIs(absl::StatusCode::kAlreadyExists));
  auto got = store_->GetJob("job-a");
  ASSERT_THAT(got, IsOk());
  EXPECT_EQ(got->display_name, "name of job-a");
  EXPECT_EQ(got->request, job.request);
  EXPECT_EQ(got->state, v1::JOB_STATE_QUEUED);
  EXPECT_EQ(got->create_time, absl::FromUnixMicros(1000));
  EXPECT_EQ(got->start_time, absl::InfinitePast());

  job.state = v1::JOB_STATE_FAILED;
  job.error = "boom";
  job.cycles = 7;
  job.train_rms_pct = 1.5;
  job.test_rms_pct = std::nan("");
  job.stop_reason = v1::STOP_REASON_TIME_LIMIT;
  job.start_time = absl::FromUnixMicros(2000);
  ASSERT_THAT(store_->UpdateJob(job), IsOk());
  got = store_->GetJob("job-a");
  ASSERT_THAT(got, IsOk());
  EXPECT_EQ(got->state, v1::JOB_STATE_FAILED);
  EXPECT_EQ(got->error, "boom");
  EXPECT_EQ(got->cycles, 7);
  EXPECT_EQ(got->train_rms_pct, 1.5);
  EXPECT_TRUE(std::isnan(got->test_rms_pct));
  EXPECT_EQ(got->stop_reason, v1::STOP_REASON_TIME_LIMIT);
  EXPECT_EQ(got->start_time, absl::FromUnixMicros(2000));

  EXPECT_THAT(store_->GetJob("nope"), StatusIs(absl::StatusCode::kNotFound));
  EXPECT_THAT(store_->UpdateJob(MakeJob("nope", 1)),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_P(JobStoreContractTest, ListsNewestFirstWithCursorAndFilter) {
  ASSERT_THAT(store_->CreateJob(MakeJob("job-1", 100)), IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("job-2", 200, v1::JOB_STATE_RUNNING)),
              IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("job-3", 300)), IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("job-4", 300)), IsOk());  // same time
  auto all = store_->ListJobs(std::nullopt, ListCursor(), 10);
  ASSERT_THAT(all, IsOk());
  std::vector<std::string> ids;
  for (const JobRecord& j : *all) ids.push_back(j.id);
  EXPECT_THAT(ids, ElementsAre("job-4", "job-3", "job-2", "job-1"));

  auto page = store_->ListJobs(std::nullopt, ListCursor(), 2);
  ASSERT_THAT(page, IsOk());
  ASSERT_THAT(*page, SizeIs(2));
  ListCursor cursor{page->back().create_time, page->back().id};
  auto rest = store_->ListJobs(std::nullopt, cursor, 10);
  ASSERT_THAT(rest, IsOk());
  ids.clear();
  for (const JobRecord& j : *rest) ids.push_back(j.id);
  EXPECT_THAT(ids, ElementsAre("job-2", "job-1"));

  auto queued = store_->ListJobs(v1::JOB_STATE_QUEUED, ListCursor(), 10);
  ASSERT_THAT(queued, IsOk());
  ids.clear();
  for (const JobRecord& j : *queued) ids.push_back(j.id);
  EXPECT_THAT(ids, ElementsAre("job-4", "job-3", "job-1"));
  // A filter on UNSPECIFIED is a filter: no job has that state.
  auto unspecified =
      store_->ListJobs(v1::JOB_STATE_UNSPECIFIED, ListCursor(), 10);
  ASSERT_THAT(unspecified, IsOk());
  EXPECT_THAT(*unspecified, SizeIs(0));
}

TEST_P(JobStoreContractTest, CurveAppendsAndReadsFromCursor) {
  ASSERT_THAT(store_->CreateJob(MakeJob("job-c", 1)), IsOk());
  std::vector<CycleReport> first = {Point(1), Point(2), Point(3)};
  ASSERT_THAT(store_->AppendCurve("job-c", first), IsOk());
  std::vector<CycleReport> second = {Point(4), Point(5)};
  ASSERT_THAT(store_->AppendCurve("job-c", second), IsOk());
  auto points = store_->ReadCurve("job-c", 3, 2);
  ASSERT_THAT(points, IsOk());
  ASSERT_THAT(*points, SizeIs(2));
  EXPECT_EQ((*points)[0].cycle, 3);
  EXPECT_EQ((*points)[1].cycle, 4);
  EXPECT_EQ((*points)[0].train_rms_pct, 10.0 / 4);
  EXPECT_EQ((*points)[0].test_rms_pct, 11.0 / 4);
  EXPECT_EQ((*points)[0].learning_rate_output, 0.25);
  EXPECT_EQ((*points)[0].elapsed_seconds, 0.375);
  EXPECT_FALSE((*points)[0].noise_applied);
  EXPECT_TRUE((*points)[0].step_reversed);
  EXPECT_TRUE((*points)[1].noise_applied);
  auto all = store_->ReadCurve("job-c", 0, 100);
  ASSERT_THAT(all, IsOk());
  EXPECT_THAT(*all, SizeIs(5));
  EXPECT_THAT(store_->AppendCurve("nope", first),
              StatusIs(absl::StatusCode::kNotFound));
  EXPECT_THAT(store_->ReadCurve("nope", 0, 1),
              StatusIs(absl::StatusCode::kNotFound));

  ASSERT_THAT(store_->DeleteJob("job-c"), IsOk());
  EXPECT_THAT(store_->GetJob("job-c"), StatusIs(absl::StatusCode::kNotFound));
  EXPECT_THAT(store_->DeleteJob("job-c"),
              StatusIs(absl::StatusCode::kNotFound));
  // A new job with the same id starts with an empty curve.
  ASSERT_THAT(store_->CreateJob(MakeJob("job-c", 2)), IsOk());
  auto empty = store_->ReadCurve("job-c", 0, 100);
  ASSERT_THAT(empty, IsOk());
  EXPECT_THAT(*empty, SizeIs(0));
}

TEST_P(JobStoreContractTest, CurveKeepsAControllerRunsCostAndRates) {
  ASSERT_THAT(store_->CreateJob(MakeJob("job-k", 1)), IsOk());
  CycleReport point = Point(7);
  point.cost = 0.8125;
  point.success_rate = 0.75;
  point.collision_rate = 0.0625;
  ASSERT_THAT(store_->AppendCurve("job-k", {point}), IsOk());
  auto points = store_->ReadCurve("job-k", 0, 10);
  ASSERT_THAT(points, IsOk());
  ASSERT_THAT(*points, SizeIs(1));
  EXPECT_EQ((*points)[0].cost, 0.8125);
  EXPECT_EQ((*points)[0].success_rate, 0.75);
  EXPECT_EQ((*points)[0].collision_rate, 0.0625);
}

TEST_P(JobStoreContractTest, FinishJobWritesJobAndModelTogether) {
  JobRecord job = MakeJob("job-f", 1, v1::JOB_STATE_RUNNING);
  ASSERT_THAT(store_->CreateJob(job), IsOk());
  ModelRecord model{"model-1", "job-f", absl::FromUnixMicros(50), "meta",
                    "text"};
  job.state = v1::JOB_STATE_SUCCEEDED;
  job.model_id = "model-1";
  ASSERT_THAT(store_->FinishJob(job, &model), IsOk());
  EXPECT_EQ(store_->GetJob("job-f")->state, v1::JOB_STATE_SUCCEEDED);
  auto got = store_->GetModel("model-1");
  ASSERT_THAT(got, IsOk());
  EXPECT_EQ(got->job_id, "job-f");
  EXPECT_EQ(got->metadata, "meta");
  EXPECT_EQ(got->emulator, "text");
  EXPECT_EQ(got->create_time, absl::FromUnixMicros(50));

  // A duplicate model id rolls back the job update too.
  job.state = v1::JOB_STATE_FAILED;
  EXPECT_THAT(store_->FinishJob(job, &model),
              StatusIs(absl::StatusCode::kAlreadyExists));
  EXPECT_EQ(store_->GetJob("job-f")->state, v1::JOB_STATE_SUCCEEDED);
}

TEST_P(JobStoreContractTest, ModelsListAndDelete) {
  ASSERT_THAT(
      store_->PutModel({"model-a", "", absl::FromUnixMicros(1), "m", "t"}),
      IsOk());
  ASSERT_THAT(
      store_->PutModel({"model-b", "", absl::FromUnixMicros(2), "m", "t"}),
      IsOk());
  EXPECT_THAT(
      store_->PutModel({"model-b", "", absl::FromUnixMicros(2), "m", "t"}),
      StatusIs(absl::StatusCode::kAlreadyExists));
  auto models = store_->ListModels(ListCursor(), 10);
  ASSERT_THAT(models, IsOk());
  ASSERT_THAT(*models, SizeIs(2));
  EXPECT_EQ((*models)[0].id, "model-b");
  EXPECT_EQ((*models)[1].id, "model-a");
  ASSERT_THAT(store_->DeleteModel("model-a"), IsOk());
  EXPECT_THAT(store_->GetModel("model-a"),
              StatusIs(absl::StatusCode::kNotFound));
  EXPECT_THAT(store_->DeleteModel("model-a"),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_P(JobStoreContractTest, InterruptsUnclaimedRunningJobsOnly) {
  ASSERT_THAT(store_->CreateJob(MakeJob("q", 1, v1::JOB_STATE_QUEUED)), IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("r", 2, v1::JOB_STATE_RUNNING)),
              IsOk());
  ASSERT_THAT(store_->CreateJob(MakeJob("s", 3, v1::JOB_STATE_SUCCEEDED)),
              IsOk());
  JobRecord claimed = MakeJob("c", 4, v1::JOB_STATE_RUNNING);
  claimed.attempt = 1;
  claimed.replica_id = "replica-b";
  claimed.lease_deadline = absl::FromUnixMicros(100);
  ASSERT_THAT(store_->CreateJob(claimed), IsOk());
  auto count = store_->InterruptRunningJobs(absl::FromUnixMicros(9), "restart");
  ASSERT_THAT(count, IsOk());
  EXPECT_EQ(*count, 1);
  // A queued job loses nothing: it is run again.
  EXPECT_EQ(store_->GetJob("q")->state, v1::JOB_STATE_QUEUED);
  EXPECT_EQ(store_->GetJob("r")->state, v1::JOB_STATE_INTERRUPTED);
  EXPECT_EQ(store_->GetJob("r")->error, "restart");
  EXPECT_EQ(store_->GetJob("r")->end_time, absl::FromUnixMicros(9));
  EXPECT_EQ(store_->GetJob("s")->state, v1::JOB_STATE_SUCCEEDED);
  // Another replica's job is its lease's business.
  EXPECT_EQ(store_->GetJob("c")->state, v1::JOB_STATE_RUNNING);
}

TEST_P(JobStoreContractTest, CheckpointReplacesThePreviousAndEndsWithTheJob) {
  ASSERT_THAT(store_->CreateJob(MakeJob("job-c", 1)), IsOk());
  EXPECT_THAT(store_->GetCheckpoint("job-c"),
              StatusIs(absl::StatusCode::kNotFound));
  EXPECT_THAT(store_->PutCheckpoint({"job-unknown", 1, "x"}),
              StatusIs(absl::StatusCode::kNotFound));
  const std::string bytes("\x00\x01binary\xff", 9);
  ASSERT_THAT(store_->PutCheckpoint({"job-c", 10, "first"}), IsOk());
  ASSERT_THAT(store_->PutCheckpoint({"job-c", 20, bytes}), IsOk());
  auto checkpoint = store_->GetCheckpoint("job-c");
  ASSERT_THAT(checkpoint, IsOk());
  EXPECT_EQ(checkpoint->job_id, "job-c");
  EXPECT_EQ(checkpoint->cycle, 20);
  EXPECT_EQ(checkpoint->data, bytes);
  JobRecord done = MakeJob("job-c", 1, v1::JOB_STATE_SUCCEEDED);
  ASSERT_THAT(store_->FinishJob(done, nullptr), IsOk());
  EXPECT_THAT(store_->GetCheckpoint("job-c"),
              StatusIs(absl::StatusCode::kNotFound));
  // DeleteJob drops it too.
  ASSERT_THAT(store_->CreateJob(MakeJob("job-d", 2)), IsOk());
  ASSERT_THAT(store_->PutCheckpoint({"job-d", 5, "x"}), IsOk());
  ASSERT_THAT(store_->DeleteJob("job-d"), IsOk());
  EXPECT_THAT(store_->GetCheckpoint("job-d"),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_P(JobStoreContractTest, ResumeJobRequeuesAndTrimsTheCurve) {
  ASSERT_THAT(store_->CreateJob(MakeJob("job-r", 1, v1::JOB_STATE_INTERRUPTED)),
              IsOk());
  std::vector<CycleReport> points = {Point(1), Point(2), Point(3), Point(4)};
  ASSERT_THAT(store_->AppendCurve("job-r", points), IsOk());
  JobRecord requeued = MakeJob("job-r", 1, v1::JOB_STATE_QUEUED);
  requeued.cycles = 2;
  ASSERT_THAT(store_->ResumeJob(requeued, 2), IsOk());
  EXPECT_EQ(store_->GetJob("job-r")->state, v1::JOB_STATE_QUEUED);
  EXPECT_EQ(store_->GetJob("job-r")->cycles, 2);
  auto curve = store_->ReadCurve("job-r", 0, 10);
  ASSERT_THAT(curve, IsOk());
  ASSERT_THAT(*curve, SizeIs(2));
  EXPECT_EQ((*curve)[1].cycle, 2);
  // The resumed run's points append after them.
  std::vector<CycleReport> more = {Point(3)};
  EXPECT_THAT(store_->AppendCurve("job-r", more), IsOk());
  EXPECT_THAT(store_->ResumeJob(MakeJob("job-x", 1), 0),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_P(JobStoreContractTest, StatsCountJobsAndModels) {
  auto empty = store_->Stats();
  ASSERT_THAT(empty, IsOk());
  EXPECT_EQ(empty->jobs, 0);
  EXPECT_EQ(empty->models, 0);
  for (const char* id : {"job-1", "job-2", "job-3"}) {
    ASSERT_THAT(store_->CreateJob(MakeJob(id, 1)), IsOk());
  }
  ASSERT_THAT(store_->PutModel({"model-1", "job-1", absl::FromUnixMicros(2),
                                "meta", std::string(100000, 'w')}),
              IsOk());
  ASSERT_THAT(store_->DeleteJob("job-3"), IsOk());
  auto stats = store_->Stats();
  ASSERT_THAT(stats, IsOk());
  EXPECT_EQ(stats->jobs, 2);
  EXPECT_EQ(stats->models, 1);
  // The model's text alone is 100000 bytes.
  EXPECT_GE(stats->bytes, 100000);
  EXPECT_GT(stats->bytes, empty->bytes);
}

ROBOEMU_INSTANTIATE_JOB_STORE_CONTRACT(JobStoreContractTest);

}  // namespace
}  // namespace roboemu::server

#include "server/record_views.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::testing::HasSubstr;

TEST(RecordViewsTest, JobViewCarriesTheRecordAndLeavesUnsetTimesUnset) {
  JobRecord record;
  record.id = "job-1";
  record.display_name = "one";
  record.state = v1::JOB_STATE_RUNNING;
  v1::StartJobRequest request;
  request.set_preset("en1v4");
  record.request = request.SerializeAsString();
  record.create_time = absl::FromUnixSeconds(100);
  record.start_time = absl::FromUnixSeconds(101);
  record.cycles = 12;
  record.stop_reason = v1::STOP_REASON_UNSPECIFIED;
  auto job = JobToProto(record);
  ASSERT_THAT(job, IsOk());
  EXPECT_EQ(job->id(), "job-1");
  EXPECT_EQ(job->display_name(), "one");
  EXPECT_EQ(job->state(), v1::JOB_STATE_RUNNING);
  EXPECT_EQ(job->request().preset(), "en1v4");
  EXPECT_EQ(job->create_time().seconds(), 100);
  EXPECT_EQ(job->start_time().seconds(), 101);
  EXPECT_FALSE(job->has_end_time());
  EXPECT_EQ(job->cycles(), 12);
}

TEST(RecordViewsTest, CorruptRecordsAreDataLoss) {
  JobRecord job;
  job.id = "job-2";
  job.request = "\xff\xff\xff";
  EXPECT_THAT(JobToProto(job),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("job job-2")));
  ModelRecord model;
  model.id = "model-2";
  model.metadata = "\xff\xff\xff";
  EXPECT_THAT(ModelToProto(model), StatusIs(absl::StatusCode::kDataLoss,
                                            HasSubstr("model model-2")));
}

TEST(RecordViewsTest, ModelViewTakesIdJobAndTimeFromTheRecord) {
  v1::Model metadata;
  metadata.set_display_name("m");
  metadata.set_id("stale");
  ModelRecord record;
  record.id = "model-3";
  record.job_id = "job-3";
  record.create_time = absl::FromUnixSeconds(5);
  record.metadata = metadata.SerializeAsString();
  auto model = ModelToProto(record);
  ASSERT_THAT(model, IsOk());
  EXPECT_EQ(model->id(), "model-3");
  EXPECT_EQ(model->job_id(), "job-3");
  EXPECT_EQ(model->display_name(), "m");
  EXPECT_EQ(model->create_time().seconds(), 5);
}

}  // namespace
}  // namespace roboemu::server

// The Trainer service through the in-process server: success, each error
// code it returns, the server's limits and ServerStatus.
#include "server/trainer_service.h"

#include <google/protobuf/unknown_field_set.h>
#include <grpcpp/client_context.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "absl/time/clock.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/grpc_matchers.h"
#include "tests/testing/rpc_requests.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/test_server.h"
#include "tests/testing/trainer_calls.h"

namespace roboemu::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::SizeIs;
using ::testing::StartsWith;
using Stub = v1::Trainer::Stub;

class TrainerServiceTest : public ::testing::Test {
 protected:
  // Returns the outcome of StartJob for `request`.
  absl::StatusOr<v1::StartJobResponse> Start(
      const v1::StartJobRequest& request) {
    return CallRpc(*trainer_, &Stub::StartJob, request);
  }

  TestServer server_;
  std::unique_ptr<Stub> trainer_ = server_.trainer();
};

TEST_F(TrainerServiceTest, StartWatchGetReportTheWholeRun) {
  const std::string id = StartJob(trainer_.get(), SmallJob(15));
  ASSERT_FALSE(id.empty());
  v1::Job final_job;
  std::vector<v1::CurvePoint> points = Watch(trainer_.get(), id, 0, &final_job);
  ASSERT_THAT(points, SizeIs(15));
  for (int i = 0; i < 15; ++i) EXPECT_EQ(points[i].cycle(), i + 1);
  EXPECT_EQ(final_job.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(final_job.cycles(), 15);
  EXPECT_FALSE(final_job.model_id().empty());
  EXPECT_EQ(final_job.request().preset(), "en1v4");
  EXPECT_EQ(final_job.display_name(), "small");
  EXPECT_EQ(final_job.stop_reason(), v1::STOP_REASON_MAX_CYCLES);

  // A late watcher from cycle 10 gets the replay of 10..15 only.
  v1::Job again;
  std::vector<v1::CurvePoint> tail = Watch(trainer_.get(), id, 10, &again);
  ASSERT_THAT(tail, SizeIs(6));
  EXPECT_EQ(tail.front().cycle(), 10);
  EXPECT_EQ(again.state(), v1::JOB_STATE_SUCCEEDED);

  const v1::Job got = GetJob(trainer_.get(), id);
  EXPECT_EQ(got.model_id(), final_job.model_id());
  EXPECT_TRUE(got.has_create_time());
  EXPECT_TRUE(got.has_end_time());
}

TEST_F(TrainerServiceTest, ListJobsPagesNewestFirst) {
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    ids.push_back(StartJob(trainer_.get(), SmallJob(3, i + 1)));
  }
  for (const std::string& id : ids) {
    WaitForState(trainer_.get(), id, v1::JOB_STATE_SUCCEEDED);
  }
  v1::ListJobsRequest request;
  request.set_page_size(2);
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::ListJobsResponse first,
                               CallRpc(*trainer_, &Stub::ListJobs, request));
  ASSERT_THAT(first.jobs(), SizeIs(2));
  EXPECT_EQ(first.jobs(0).id(), ids[2]);
  EXPECT_EQ(first.jobs(1).id(), ids[1]);
  ASSERT_FALSE(first.next_page_token().empty());
  request.set_page_token(first.next_page_token());
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::ListJobsResponse second,
                               CallRpc(*trainer_, &Stub::ListJobs, request));
  ASSERT_THAT(second.jobs(), SizeIs(1));
  EXPECT_EQ(second.jobs(0).id(), ids[0]);
  EXPECT_TRUE(second.next_page_token().empty());
}

TEST_F(TrainerServiceTest, ListJobsFiltersByState) {
  const std::string id = StartJob(trainer_.get(), SmallJob(3));
  WaitForState(trainer_.get(), id, v1::JOB_STATE_SUCCEEDED);
  v1::ListJobsRequest running;
  running.set_state(v1::JOB_STATE_RUNNING);
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::ListJobsResponse none,
                               CallRpc(*trainer_, &Stub::ListJobs, running));
  EXPECT_THAT(none.jobs(), SizeIs(0));
}

TEST_F(TrainerServiceTest, ListJobsRejectsABadPageTokenOrSize) {
  v1::ListJobsRequest bad;
  bad.set_page_token("not-a-token");
  EXPECT_THAT(
      CallRpc(*trainer_, &Stub::ListJobs, bad),
      StatusIs(absl::StatusCode::kInvalidArgument, StartsWith("page_token")));
  bad.Clear();
  bad.set_page_size(-1);
  EXPECT_THAT(
      CallRpc(*trainer_, &Stub::ListJobs, bad),
      StatusIs(absl::StatusCode::kInvalidArgument, StartsWith("page_size")));
}

TEST_F(TrainerServiceTest, RunningJobIsDeletedOnlyAfterItStops) {
  const std::string id = StartJob(trainer_.get(), SmallJob(100000000));
  WaitForState(trainer_.get(), id, v1::JOB_STATE_RUNNING);
  EXPECT_THAT(
      CallRpc(*trainer_, &Stub::DeleteJob, WithJobId<v1::DeleteJobRequest>(id)),
      StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("RUNNING")));
  ASSERT_THAT(
      CallRpc(*trainer_, &Stub::StopJob, WithJobId<v1::StopJobRequest>(id)),
      IsOk());
  const v1::Job stopped =
      WaitForState(trainer_.get(), id, v1::JOB_STATE_STOPPED);
  EXPECT_EQ(stopped.stop_reason(), v1::STOP_REASON_STOP_REQUESTED);
  EXPECT_FALSE(stopped.model_id().empty());
  EXPECT_THAT(
      CallRpc(*trainer_, &Stub::DeleteJob, WithJobId<v1::DeleteJobRequest>(id)),
      IsOk());
  EXPECT_THAT(
      CallRpc(*trainer_, &Stub::GetJob, WithJobId<v1::GetJobRequest>(id)),
      StatusIs(absl::StatusCode::kNotFound));
}

TEST_F(TrainerServiceTest, StartJobWithBadHiddenUnitsIsInvalidArgument) {
  v1::StartJobRequest request = SmallJob(5);
  request.mutable_options()->set_hidden_units(0);
  EXPECT_THAT(Start(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "options.hidden_units: must be in [1, 4096], got 0"));
}

TEST_F(TrainerServiceTest, StartJobWithNaNRateIsInvalidArgument) {
  v1::StartJobRequest request = SmallJob(5);
  request.mutable_options()->set_learning_rate_output(std::nan(""));
  EXPECT_THAT(Start(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("options.learning_rate_output")));
}

TEST_F(TrainerServiceTest, GetJobOfUnknownIdIsNotFound) {
  EXPECT_THAT(CallRpc(*trainer_, &Stub::GetJob,
                      WithJobId<v1::GetJobRequest>("job-nope")),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_F(TrainerServiceTest, GetJobWithoutIdIsInvalidArgument) {
  EXPECT_THAT(
      CallRpc(*trainer_, &Stub::GetJob, v1::GetJobRequest()),
      StatusIs(absl::StatusCode::kInvalidArgument, StartsWith("job_id")));
}

TEST_F(TrainerServiceTest, StopJobOfUnknownIdIsNotFound) {
  EXPECT_THAT(CallRpc(*trainer_, &Stub::StopJob,
                      WithJobId<v1::StopJobRequest>("job-nope")),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_F(TrainerServiceTest, DeleteJobOfUnknownIdIsNotFound) {
  EXPECT_THAT(CallRpc(*trainer_, &Stub::DeleteJob,
                      WithJobId<v1::DeleteJobRequest>("job-nope")),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_F(TrainerServiceTest, WatchJobOfUnknownIdIsNotFound) {
  grpc::ClientContext context;
  auto reader =
      trainer_->WatchJob(&context, WithJobId<v1::WatchJobRequest>("job-nope"));
  v1::WatchJobResponse message;
  EXPECT_FALSE(reader->Read(&message));
  EXPECT_THAT(Rpc(reader->Finish()), StatusIs(absl::StatusCode::kNotFound));
}

TEST_F(TrainerServiceTest, CancelledWatcherDoesNotBlockTraining) {
  const std::string id = StartJob(trainer_.get(), SmallJob(100000000));
  {
    grpc::ClientContext context;
    auto reader =
        trainer_->WatchJob(&context, WithJobId<v1::WatchJobRequest>(id));
    v1::WatchJobResponse message;
    ASSERT_TRUE(reader->Read(&message));
    context.TryCancel();
    while (reader->Read(&message)) {
    }
    EXPECT_THAT(Rpc(reader->Finish()), StatusIs(absl::StatusCode::kCancelled));
  }
  const int64_t before = GetJob(trainer_.get(), id).cycles();
  const absl::Time deadline = absl::Now() + absl::Seconds(30);
  while (GetJob(trainer_.get(), id).cycles() <= before &&
         absl::Now() < deadline) {
    absl::SleepFor(absl::Milliseconds(10));
  }
  EXPECT_GT(GetJob(trainer_.get(), id).cycles(), before);
  StopJob(trainer_.get(), id);
  WaitForState(trainer_.get(), id, v1::JOB_STATE_STOPPED);
}

TEST_F(TrainerServiceTest, ResumeJobOfUnknownIdIsNotFound) {
  EXPECT_THAT(CallRpc(*trainer_, &Stub::ResumeJob,
                      WithJobId<v1::ResumeJobRequest>("job-0000000000000000")),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_F(TrainerServiceTest, ResumeJobOfASucceededJobIsFailedPrecondition) {
  const std::string id = StartJob(trainer_.get(), SmallJob(3));
  WaitForState(trainer_.get(), id, v1::JOB_STATE_SUCCEEDED);
  EXPECT_THAT(
      CallRpc(*trainer_, &Stub::ResumeJob, WithJobId<v1::ResumeJobRequest>(id)),
      StatusIs(absl::StatusCode::kFailedPrecondition,
               HasSubstr("only an INTERRUPTED job")));
}

TEST_F(TrainerServiceTest, ResumeJobWithoutIdIsInvalidArgument) {
  EXPECT_THAT(CallRpc(*trainer_, &Stub::ResumeJob, v1::ResumeJobRequest()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "job_id: must not be empty"));
}

// What a client stores must never make a response too big for gRPC's
// default 4 MB receive limit, nor reach a log line: every string has a
// length limit and a character rule, and the request a length limit.
TEST_F(TrainerServiceTest, StartJobRejectsAHugeDisplayName) {
  v1::StartJobRequest request = SmallJob(5);
  request.set_display_name(std::string(4000000, 'n'));
  EXPECT_THAT(Start(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "display_name: must be at most 256 bytes, got 4000000"));
  request.set_display_name(std::string(256, 'n'));
  EXPECT_THAT(Start(request), IsOk());
}

TEST_F(TrainerServiceTest, StartJobRejectsControlCharactersInStrings) {
  v1::StartJobRequest request = SmallJob(5);
  request.set_display_name("two\nlines");
  EXPECT_THAT(Start(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "display_name: must be printable UTF-8, got U+000A at "
                       "byte 3"));
  request = SmallJob(5);
  request.set_preset(std::string("en1v4\0", 6));
  EXPECT_THAT(Start(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "preset: must be printable UTF-8, got U+0000 at byte "
                       "5"));
  request = SmallJob(5);
  // A C1 control (U+0085, next line); gRPC itself refuses to send text
  // that is not UTF-8 (api/text_fields_test.cc covers that rule).
  request.mutable_custom_emulator()->set_name("\xc2\x85");
  EXPECT_THAT(Start(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "custom_emulator.name: must be printable UTF-8, got "
                       "U+0085 at byte 0"));
}

TEST_F(TrainerServiceTest, StartJobRejectsAnOversizedRequest) {
  v1::StartJobRequest request = SmallJob(5);
  request.GetReflection()->MutableUnknownFields(&request)->AddLengthDelimited(
      1000, std::string(70000, 'u'));
  EXPECT_THAT(Start(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("request: must be at most 65536 bytes "
                                  "serialized, got 700")));
}

TEST_F(TrainerServiceTest, OverlongIdsAndPageTokensAreInvalidArguments) {
  EXPECT_THAT(CallRpc(*trainer_, &Stub::GetJob,
                      WithJobId<v1::GetJobRequest>(std::string(65, 'j'))),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "job_id: must be at most 64 bytes, got 65"));
  EXPECT_THAT(CallRpc(*trainer_, &Stub::StopJob,
                      WithJobId<v1::StopJobRequest>("job\n1")),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "job_id: must be printable UTF-8, got U+000A at byte "
                       "3"));
  v1::ListJobsRequest list;
  list.set_page_token(std::string(129, '1'));
  EXPECT_THAT(CallRpc(*trainer_, &Stub::ListJobs, list),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "page_token: must be at most 128 bytes, got 129"));
}

// A server whose options differ from TestServer's defaults.
class TrainerServiceLimitsTest : public ::testing::Test {
 protected:
  void Start(const std::function<void(server::Server::Options*)>& change) {
    server::Server::Options options = TestServer::DefaultOptions();
    change(&options);
    server_ = std::make_unique<TestServer>(options);
    trainer_ = server_->trainer();
  }

  std::unique_ptr<TestServer> server_;
  std::unique_ptr<Stub> trainer_;
};

TEST_F(TrainerServiceLimitsTest, StartJobOnAFullQueueIsResourceExhausted) {
  Start([](server::Server::Options* o) { o->manager.max_queued_jobs = 0; });
  EXPECT_THAT(CallRpc(*trainer_, &Stub::StartJob, SmallJob(5)),
              StatusIs(absl::StatusCode::kResourceExhausted));
}

TEST_F(TrainerServiceLimitsTest, StoredJobsLimitHoldsUntilADelete) {
  Start([](server::Server::Options* o) { o->manager.max_stored_jobs = 2; });
  const std::string first = StartJob(trainer_.get(), SmallJob(3, 1));
  const std::string second = StartJob(trainer_.get(), SmallJob(3, 2));
  WaitForState(trainer_.get(), first, v1::JOB_STATE_SUCCEEDED);
  WaitForState(trainer_.get(), second, v1::JOB_STATE_SUCCEEDED);
  EXPECT_THAT(CallRpc(*trainer_, &Stub::StartJob, SmallJob(3, 3)),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("max_stored_jobs (2)")));
  DeleteJob(trainer_.get(), first);
  const std::string third = StartJob(trainer_.get(), SmallJob(3, 3));
  EXPECT_EQ(WaitForState(trainer_.get(), third, v1::JOB_STATE_SUCCEEDED).id(),
            third);
}

TEST_F(TrainerServiceLimitsTest, CurvePointsLimitRejectsFineReportsAtStart) {
  Start([](server::Server::Options* o) {
    o->manager.max_curve_points_per_job = 50;
  });
  v1::StartJobRequest request = SmallJob(100);
  request.mutable_options()->set_report_every(1);  // 100 points
  EXPECT_THAT(CallRpc(*trainer_, &Stub::StartJob, request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("options.report_every")));
  request.mutable_options()->set_report_every(2);  // 50 points: at the limit
  const std::string id = StartJob(trainer_.get(), request);
  v1::Job final_job;
  const std::vector<v1::CurvePoint> points =
      Watch(trainer_.get(), id, 0, &final_job);
  EXPECT_EQ(final_job.state(), v1::JOB_STATE_SUCCEEDED);
  ASSERT_THAT(points, SizeIs(50));
  EXPECT_EQ(points.back().cycle(), 100);
}

// 70 jobs whose requests (60 KB each, in unknown fields) add up to more
// than 4 MB: every page fits the client's default receive limit, and the
// pages list every job once.
TEST_F(TrainerServiceLimitsTest, ListJobsPagesShrinkToFitTheReceiveLimit) {
  Start([](server::Server::Options* o) { o->manager.max_queued_jobs = 100; });
  std::vector<std::string> ids;
  for (int i = 0; i < 70; ++i) {
    v1::StartJobRequest request = SmallJob(1, i + 1);
    request.GetReflection()->MutableUnknownFields(&request)->AddLengthDelimited(
        1000, std::string(60000, 'u'));
    ids.push_back(StartJob(trainer_.get(), request));
  }
  for (const std::string& id : ids) {
    WaitForState(trainer_.get(), id, v1::JOB_STATE_SUCCEEDED);
  }
  v1::ListJobsRequest request;
  request.set_page_size(1000);
  std::vector<std::string> listed;
  int pages = 0;
  do {
    ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::ListJobsResponse page,
                                 CallRpc(*trainer_, &Stub::ListJobs, request));
    EXPECT_LT(page.ByteSizeLong(), 4u << 20);
    for (const v1::Job& job : page.jobs()) listed.push_back(job.id());
    request.set_page_token(page.next_page_token());
    ++pages;
  } while (!request.page_token().empty() && pages < 10);
  EXPECT_GE(pages, 2);
  std::reverse(listed.begin(), listed.end());  // newest first
  EXPECT_EQ(listed, ids);
}

v1::ServerStatusResponse ServerStatus(Stub* trainer) {
  absl::StatusOr<v1::ServerStatusResponse> response =
      CallRpc(*trainer, &Stub::ServerStatus, v1::ServerStatusRequest());
  EXPECT_THAT(response, IsOk());
  return response.ok() ? *response : v1::ServerStatusResponse();
}

TEST_F(TrainerServiceLimitsTest, ServerStatusReportsPoolJobsAndStore) {
  Start([](server::Server::Options* o) {
    o->pool_threads = 3;
    o->manager.max_running_jobs = 1;
  });
  const v1::ServerStatusResponse idle = ServerStatus(trainer_.get());
  EXPECT_THAT(idle.version(),
              ::testing::MatchesRegex("[0-9]+\\.[0-9]+\\.[0-9]+"));
  EXPECT_EQ(idle.pool_threads(), 3);
  EXPECT_EQ(idle.max_running_jobs(), 1);
  EXPECT_EQ(idle.running_jobs(), 0);
  EXPECT_EQ(idle.queued_jobs(), 0);
  EXPECT_EQ(idle.stored_jobs(), 0);
  EXPECT_EQ(idle.cycles_per_second(), 0.0);
  EXPECT_GT(idle.store_bytes(), 0);  // the schema's pages
  // An SQLite store has one process: this replica is the whole cluster.
  EXPECT_FALSE(idle.replica_id().empty());
  EXPECT_THAT(idle.alive_replicas(), ::testing::ElementsAre(idle.replica_id()));
  EXPECT_EQ(idle.cluster_queued_jobs(), 0);
  EXPECT_EQ(idle.cluster_running_jobs(), 0);

  const std::string running = StartJob(trainer_.get(), SmallJob(100000000, 1));
  const std::string queued = StartJob(trainer_.get(), SmallJob(100000000, 2));
  WaitForState(trainer_.get(), running, v1::JOB_STATE_RUNNING);
  const absl::Time deadline = absl::Now() + absl::Seconds(60);
  while (GetJob(trainer_.get(), running).cycles() == 0 &&
         absl::Now() < deadline) {
    absl::SleepFor(absl::Milliseconds(10));
  }
  const v1::ServerStatusResponse busy = ServerStatus(trainer_.get());
  EXPECT_EQ(busy.running_jobs(), 1);
  EXPECT_EQ(busy.queued_jobs(), 1);
  EXPECT_EQ(busy.stored_jobs(), 2);
  EXPECT_EQ(busy.cluster_running_jobs(), 1);
  EXPECT_EQ(busy.cluster_queued_jobs(), 1);
  EXPECT_GT(busy.cycles_per_second(), 0.0);
  EXPECT_GE(busy.pool_utilization(), 0.0);
  EXPECT_LE(busy.pool_utilization(), 1.0);
  EXPECT_GE(busy.uptime_seconds(), idle.uptime_seconds());
  // The window runs from the previous call, so it is within the uptime
  // between the two.
  EXPECT_LE(busy.utilization_window_seconds(),
            busy.uptime_seconds() - idle.uptime_seconds() + 1e-3);
  EXPECT_EQ(busy.start_time().seconds(), idle.start_time().seconds());
  for (const std::string& id : {queued, running}) {
    EXPECT_THAT(
        CallRpc(*trainer_, &Stub::StopJob, WithJobId<v1::StopJobRequest>(id)),
        IsOk());
  }
  WaitForState(trainer_.get(), running, v1::JOB_STATE_STOPPED);
}

}  // namespace
}  // namespace roboemu::testing

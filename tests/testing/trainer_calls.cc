#include "tests/testing/trainer_calls.h"

#include <grpcpp/grpcpp.h>

#include "absl/time/clock.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/grpc_matchers.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::testing {

std::string StartJob(v1::Trainer::Stub* trainer,
                     const v1::StartJobRequest& request) {
  grpc::ClientContext context;
  v1::StartJobResponse response;
  EXPECT_THAT(Rpc(trainer->StartJob(&context, request, &response)), IsOk());
  return response.job_id();
}

v1::Job GetJob(v1::Trainer::Stub* trainer, const std::string& id) {
  grpc::ClientContext context;
  v1::GetJobRequest request;
  request.set_job_id(id);
  v1::Job job;
  EXPECT_THAT(Rpc(trainer->GetJob(&context, request, &job)), IsOk()) << id;
  return job;
}

v1::Job WaitUntil(v1::Trainer::Stub* trainer, const std::string& id,
                  const std::function<bool(const v1::Job&)>& done,
                  absl::Duration timeout) {
  const absl::Time deadline = absl::Now() + timeout;
  v1::Job job = GetJob(trainer, id);
  while (!done(job) && absl::Now() < deadline) {
    absl::SleepFor(absl::Milliseconds(10));
    job = GetJob(trainer, id);
  }
  EXPECT_TRUE(done(job)) << "timed out waiting: " << job.ShortDebugString();
  return job;
}

v1::Job WaitForState(v1::Trainer::Stub* trainer, const std::string& id,
                     v1::JobState state) {
  return WaitUntil(trainer, id,
                   [state](const v1::Job& job) { return job.state() == state; });
}

std::vector<v1::CurvePoint> Watch(v1::Trainer::Stub* trainer,
                                  const std::string& id, int64_t from_cycle,
                                  v1::Job* final_job, absl::Duration timeout) {
  grpc::ClientContext context;
  context.set_deadline(absl::ToChronoTime(absl::Now() + timeout));
  v1::WatchJobRequest request;
  request.set_job_id(id);
  request.set_from_cycle(from_cycle);
  auto reader = trainer->WatchJob(&context, request);
  std::vector<v1::CurvePoint> points;
  v1::WatchJobResponse message;
  while (reader->Read(&message)) {
    if (message.has_point()) points.push_back(message.point());
    if (message.has_final_job()) *final_job = message.final_job();
  }
  EXPECT_THAT(Rpc(reader->Finish()), IsOk());
  return points;
}

}  // namespace roboemu::testing

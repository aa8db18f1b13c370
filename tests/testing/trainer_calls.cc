#include "tests/testing/trainer_calls.h"

#include <grpcpp/grpcpp.h>

#include "absl/time/clock.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/grpc_matchers.h"
#include "tests/testing/rpc_requests.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::testing {
namespace {

// Returns the call's response, or an empty one after an EXPECT failure
// naming `what`.
template <typename Response>
Response Expected(absl::StatusOr<Response> response, const std::string& what) {
  EXPECT_THAT(response, IsOk()) << what;
  return response.ok() ? *std::move(response) : Response();
}

}  // namespace

std::string StartJob(v1::Trainer::Stub* trainer,
                     const v1::StartJobRequest& request) {
  return Expected(CallRpc(*trainer, &v1::Trainer::Stub::StartJob, request),
                  "StartJob")
      .job_id();
}

v1::Job GetJob(v1::Trainer::Stub* trainer, const std::string& id) {
  return Expected(CallRpc(*trainer, &v1::Trainer::Stub::GetJob,
                          WithJobId<v1::GetJobRequest>(id)),
                  id);
}

v1::Job StopJob(v1::Trainer::Stub* trainer, const std::string& id) {
  return Expected(CallRpc(*trainer, &v1::Trainer::Stub::StopJob,
                          WithJobId<v1::StopJobRequest>(id)),
                  id);
}

void DeleteJob(v1::Trainer::Stub* trainer, const std::string& id) {
  Expected(CallRpc(*trainer, &v1::Trainer::Stub::DeleteJob,
                   WithJobId<v1::DeleteJobRequest>(id)),
           id);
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
  return WaitUntil(trainer, id, [state](const v1::Job& job) {
    return job.state() == state;
  });
}

std::string TrainModel(v1::Trainer::Stub* trainer,
                       const v1::StartJobRequest& request) {
  const std::string id = StartJob(trainer, request);
  const std::string model_id =
      WaitForState(trainer, id, v1::JOB_STATE_SUCCEEDED).model_id();
  EXPECT_FALSE(model_id.empty()) << id;
  return model_id;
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

std::string ExportModel(v1::Emulators::Stub* emulators,
                        const std::string& model_id) {
  return Expected(CallRpc(*emulators, &v1::Emulators::Stub::ExportModel,
                          WithModelId<v1::ExportModelRequest>(model_id)),
                  model_id)
      .serialized();
}

}  // namespace roboemu::testing

// Integration tests: the real roboemu-server binary, driven over TCP,
// terminated with SIGTERM and restarted on the same store.
#include <fcntl.h>
#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "core/base/geometry.h"
#include "core/base/random.h"
#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/simulator.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"
#include "tests/testing/grpc_matchers.h"
#include "tests/testing/rpc_requests.h"
#include "tests/testing/server_process.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/trainer_calls.h"

namespace roboemu::testing {
namespace {

using ::roboemu::testing::ReadFile;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::SizeIs;
using ::testing::StartsWith;

class ServerIntegrationTest : public ::testing::Test {
 protected:
  void StartServer(std::vector<std::string> flags = {"--threads=2",
                                                     "--max_running_jobs=2"}) {
    flags_ = flags;
    auto process = ServerProcess::Start(
        ROBOEMU_SERVER_BINARY, dir_.File("roboemu.db"), dir_.path(), flags_);
    ASSERT_THAT(process, IsOk());
    process_ = *std::move(process);
    trainer_ = v1::Trainer::NewStub(process_->channel());
    emulators_ = v1::Emulators::NewStub(process_->channel());
    simulator_ = v1::Simulator::NewStub(process_->channel());
  }

  // StartServer with the child's stderr going to the file `log_path` (the
  // test's own stderr points there while the child starts, so it inherits
  // it).
  void StartServerLoggingTo(const std::string& log_path,
                            const std::vector<std::string>& flags) {
    const int log = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(log, 0) << log_path;
    std::fflush(stderr);
    const int saved = dup(STDERR_FILENO);
    dup2(log, STDERR_FILENO);
    close(log);
    StartServer(flags);
    std::fflush(stderr);
    dup2(saved, STDERR_FILENO);
    close(saved);
  }

  // Returns the max_running_jobs the server reports.
  int MaxRunningJobs() {
    absl::StatusOr<v1::ServerStatusResponse> status = CallRpc(
        *trainer_, &v1::Trainer::Stub::ServerStatus, v1::ServerStatusRequest());
    EXPECT_THAT(status, IsOk());
    return status.ok() ? status->max_running_jobs() : -1;
  }

  // Runs the server with --threads=2 and `max_running_jobs_flag` (which
  // asks for 3), checks that it took the 3, stops it and reads its log.
  void RunWithThreeRunningJobs(const std::string& max_running_jobs_flag,
                               std::string* log) {
    ASSERT_NO_FATAL_FAILURE(StartServerLoggingTo(
        dir_.File("server.log"), {"--threads=2", max_running_jobs_flag}));
    EXPECT_EQ(MaxRunningJobs(), 3);
    ASSERT_THAT(Terminate(), IsOk());
    *log = ReadFile(dir_.File("server.log"));
  }

  // Drops the stubs (an idle connected client makes gRPC's shutdown wait
  // for it) and sends SIGTERM; returns the exit code.
  absl::StatusOr<int> Terminate() {
    trainer_.reset();
    emulators_.reset();
    simulator_.reset();
    return process_->Terminate();
  }

  // SIGTERM, expect exit 0, start again on the same store.
  void Restart() {
    auto code = Terminate();
    ASSERT_THAT(code, IsOk());
    EXPECT_EQ(*code, 0);
    process_.reset();
    ASSERT_NO_FATAL_FAILURE(StartServer(flags_));
  }

  std::string Start(const v1::StartJobRequest& request) {
    return StartJob(trainer_.get(), request);
  }

  v1::Job Get(const std::string& id) { return GetJob(trainer_.get(), id); }

  v1::Job WaitUntil(const std::string& id,
                    const std::function<bool(const v1::Job&)>& done) {
    return testing::WaitUntil(trainer_.get(), id, done, absl::Seconds(120));
  }

  std::vector<v1::CurvePoint> Watch(v1::Trainer::Stub* stub,
                                    const std::string& id, v1::Job* final_job) {
    return testing::Watch(stub, id, 0, final_job);
  }

  std::string Export(const std::string& model_id) {
    return testing::ExportModel(emulators_.get(), model_id);
  }

  TempDir dir_;
  std::vector<std::string> flags_;
  std::unique_ptr<ServerProcess> process_;
  std::unique_ptr<v1::Trainer::Stub> trainer_;
  std::unique_ptr<v1::Emulators::Stub> emulators_;
  std::unique_ptr<v1::Simulator::Stub> simulator_;
};

// Returns true if the points are cycles 1, 2, ..., n.
bool Consecutive(const std::vector<v1::CurvePoint>& points) {
  for (size_t i = 0; i < points.size(); ++i) {
    if (points[i].cycle() != static_cast<int64_t>(i) + 1) return false;
  }
  return true;
}

TEST_F(ServerIntegrationTest, TrainWatchQueryAFitBetterThanAConstant) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const std::string id = Start(SmallJob(50));
  v1::Job final_job;
  const std::vector<v1::CurvePoint> points =
      Watch(trainer_.get(), id, &final_job);
  ASSERT_THAT(points, SizeIs(50));
  EXPECT_TRUE(Consecutive(points));
  EXPECT_EQ(final_job.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(final_job.cycles(), points.back().cycle());
  // The job's figures are the best network's: no worse than any point of
  // the curve (the initial weights, never reported, may be better still).
  double best = points.front().train_rms_pct();
  for (const v1::CurvePoint& p : points)
    best = std::min(best, p.train_rms_pct());
  EXPECT_LE(final_job.train_rms_pct(), best * (1 + 1e-9));
  EXPECT_GT(final_job.train_rms_pct(), 0.0);
  const v1::Job stored = Get(id);
  EXPECT_EQ(stored.train_rms_pct(), final_job.train_rms_pct());
  EXPECT_EQ(stored.test_rms_pct(), final_job.test_rms_pct());

  // Random poses from en1's region (docs/model.md §6, WT = 0.5).
  Rng rng(7);
  v1::QueryRequest query;
  query.set_model_id(final_job.model_id());
  v1::SimulateSensorsRequest truth_request;
  const int kPoses = 200;
  for (int i = 0; i < kPoses; ++i) {
    const double x = Uniform(rng, 0.0, 6.0);
    const double y = Uniform(rng, 0.0, 4.5);
    const double theta = Uniform(rng, -roboemu::kPi, roboemu::kPi);
    v1::Row* row = query.add_inputs();
    row->add_values(x);
    row->add_values(y);
    row->add_values(theta);
    v1::Pose* pose = truth_request.add_scenes()->mutable_pose();
    pose->set_x(x);
    pose->set_y(y);
    pose->set_theta(theta);
  }
  v1::QueryResponse predicted;
  {
    grpc::ClientContext context;
    ASSERT_THAT(Rpc(emulators_->Query(&context, query, &predicted)), IsOk());
  }
  v1::SimulateSensorsResponse truth;
  {
    grpc::ClientContext context;
    ASSERT_THAT(
        Rpc(simulator_->SimulateSensors(&context, truth_request, &truth)),
        IsOk());
  }
  ASSERT_THAT(predicted.outputs(), SizeIs(kPoses));
  ASSERT_THAT(truth.readings(), SizeIs(kPoses));
  // docs/model.md §7 on scaled outputs (readings / R); the constant is the best
  // one, each output's mean over these poses.
  const double kRange = 3.0;
  std::vector<double> mean(34, 0.0);
  for (int i = 0; i < kPoses; ++i) {
    ASSERT_THAT(predicted.outputs(i).values(), SizeIs(34));
    for (int o = 0; o < 34; ++o)
      mean[o] += truth.readings(i).values(o) / kPoses;
  }
  double model_sq = 0.0, constant_sq = 0.0;
  for (int i = 0; i < kPoses; ++i) {
    for (int o = 0; o < 34; ++o) {
      const double d = truth.readings(i).values(o) / kRange;
      model_sq += std::pow(d - predicted.outputs(i).values(o) / kRange, 2);
      constant_sq += std::pow(d - mean[o] / kRange, 2);
    }
  }
  const double model_rms = 100.0 * std::sqrt(model_sq / (kPoses * 34));
  const double constant_rms = 100.0 * std::sqrt(constant_sq / (kPoses * 34));
  std::fprintf(stderr, "model rms_pct %.3f, constant %.3f, job test %.3f\n",
               model_rms, constant_rms, final_job.test_rms_pct());
  EXPECT_LT(model_rms, constant_rms);
}

TEST_F(ServerIntegrationTest, StopRunningJobPublishesItsModel) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const std::string id = Start(SmallJob(100000000));
  WaitUntil(id, [](const v1::Job& j) { return j.cycles() > 0; });
  {
    grpc::ClientContext context;
    v1::StopJobRequest request;
    request.set_job_id(id);
    v1::Job job;
    ASSERT_THAT(Rpc(trainer_->StopJob(&context, request, &job)), IsOk());
  }
  const v1::Job stopped = WaitUntil(
      id, [](const v1::Job& j) { return j.state() == v1::JOB_STATE_STOPPED; });
  EXPECT_EQ(stopped.stop_reason(), v1::STOP_REASON_STOP_REQUESTED);
  ASSERT_FALSE(stopped.model_id().empty());
  grpc::ClientContext context;
  v1::QueryRequest query;
  query.set_model_id(stopped.model_id());
  v1::Row* row = query.add_inputs();
  for (double v : {1.0, 2.0, 0.5}) row->add_values(v);
  v1::QueryResponse response;
  ASSERT_THAT(Rpc(emulators_->Query(&context, query, &response)), IsOk());
  EXPECT_THAT(response.outputs(0).values(), SizeIs(34));
}

TEST_F(ServerIntegrationTest, RestartKeepsJobsCurvesAndModels) {
  ASSERT_NO_FATAL_FAILURE(StartServer({"--threads=2", "--max_running_jobs=1"}));
  const std::string done_id = Start(SmallJob(20));
  const v1::Job done = WaitUntil(done_id, [](const v1::Job& j) {
    return j.state() == v1::JOB_STATE_SUCCEEDED;
  });
  v1::Job ignored;
  const std::vector<v1::CurvePoint> curve =
      Watch(trainer_.get(), done_id, &ignored);
  const std::string text = Export(done.model_id());

  ASSERT_NO_FATAL_FAILURE(Restart());

  const v1::Job done_after = Get(done_id);
  EXPECT_EQ(done_after.SerializeAsString(), done.SerializeAsString());
  v1::Job final_job;
  const std::vector<v1::CurvePoint> curve_after =
      Watch(trainer_.get(), done_id, &final_job);
  ASSERT_EQ(curve_after.size(), curve.size());
  for (size_t i = 0; i < curve.size(); ++i) {
    EXPECT_EQ(curve_after[i].SerializeAsString(), curve[i].SerializeAsString());
  }
  EXPECT_EQ(Export(done.model_id()), text);

  grpc::ClientContext context;
  v1::ListModelsResponse models;
  ASSERT_THAT(
      Rpc(emulators_->ListModels(&context, v1::ListModelsRequest(), &models)),
      IsOk());
  EXPECT_THAT(models.models(), SizeIs(1));
}

// SIGTERM with one job running and one queued: after the restart the queued
// one runs, and the running one, checkpointed at the shutdown, is
// INTERRUPTED until ResumeJob continues it to the end.
TEST_F(ServerIntegrationTest, ShutdownLosesNoWork) {
  ASSERT_NO_FATAL_FAILURE(StartServer({"--threads=2", "--max-running-jobs=1"}));
  v1::StartJobRequest timed = SmallJob(100000000, 2);
  timed.mutable_options()->set_max_seconds(3.0);
  timed.mutable_options()->set_checkpoint_every(50);
  const std::string running_id = Start(timed);
  const std::string queued_id = Start(SmallJob(20, 3));
  WaitUntil(running_id, [](const v1::Job& j) { return j.cycles() > 0; });

  ASSERT_NO_FATAL_FAILURE(Restart());

  const v1::Job queued = WaitUntil(queued_id, [](const v1::Job& j) {
    return j.state() == v1::JOB_STATE_SUCCEEDED;
  });
  EXPECT_EQ(queued.cycles(), 20);
  EXPECT_FALSE(queued.model_id().empty());
  const v1::Job interrupted = Get(running_id);
  EXPECT_EQ(interrupted.state(), v1::JOB_STATE_INTERRUPTED);
  EXPECT_THAT(interrupted.error(), HasSubstr("ResumeJob continues it"));
  EXPECT_TRUE(interrupted.model_id().empty());
  EXPECT_GT(interrupted.cycles(), 0);

  v1::ResumeJobRequest resume;
  resume.set_job_id(running_id);
  ROBOEMU_ASSERT_OK_AND_ASSIGN(
      v1::Job resumed,
      CallRpc(*trainer_, &v1::Trainer::Stub::ResumeJob, resume));
  EXPECT_EQ(resumed.state(), v1::JOB_STATE_QUEUED);
  // From a checkpoint: one of cycle 50, 100, ...
  EXPECT_GT(resumed.cycles(), 0);
  EXPECT_EQ(resumed.cycles() % 50, 0);
  const v1::Job finished = WaitUntil(running_id, [](const v1::Job& j) {
    return j.state() == v1::JOB_STATE_SUCCEEDED;
  });
  EXPECT_EQ(finished.stop_reason(), v1::STOP_REASON_TIME_LIMIT);
  EXPECT_GE(finished.elapsed_seconds(), 3.0);
  EXPECT_FALSE(finished.model_id().empty());
}

TEST_F(ServerIntegrationTest, KilledServerLeavesRunningJobInterrupted) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const std::string id = Start(SmallJob(100000000));
  WaitUntil(id, [](const v1::Job& j) { return j.cycles() > 0; });
  ASSERT_EQ(kill(process_->pid(), SIGKILL), 0);
  process_.reset();  // reaps it
  ASSERT_NO_FATAL_FAILURE(StartServer(flags_));
  const v1::Job job = Get(id);
  EXPECT_EQ(job.state(), v1::JOB_STATE_INTERRUPTED);
  EXPECT_GT(job.cycles(), 0);
}

TEST_F(ServerIntegrationTest, TenConcurrentJobsWithWatchersAndQueries) {
  ASSERT_NO_FATAL_FAILURE(StartServer({"--threads=2", "--max_running_jobs=3"}));
  const int kJobs = 10;
  const int kCycles = 20;
  std::vector<std::string> ids;
  for (int i = 0; i < kJobs; ++i)
    ids.push_back(Start(SmallJob(kCycles, i + 1)));
  std::vector<std::vector<v1::CurvePoint>> curves(kJobs);
  std::vector<v1::Job> finals(kJobs);
  std::vector<std::thread> threads;
  for (int i = 0; i < kJobs; ++i) {
    threads.emplace_back([&, i] {
      auto stub = v1::Trainer::NewStub(process_->channel());
      curves[i] = Watch(stub.get(), ids[i], &finals[i]);
    });
  }
  std::atomic<int> query_failures{0};
  std::atomic<bool> stop_queries{false};
  std::vector<std::thread> queriers;
  for (int t = 0; t < 2; ++t) {
    queriers.emplace_back([&] {
      auto simulator = v1::Simulator::NewStub(process_->channel());
      auto trainer = v1::Trainer::NewStub(process_->channel());
      while (!stop_queries.load()) {
        grpc::ClientContext c1;
        v1::SimulateSensorsRequest request;
        request.add_scenes()->mutable_pose()->set_y(2.0);
        v1::SimulateSensorsResponse response;
        if (!simulator->SimulateSensors(&c1, request, &response).ok())
          ++query_failures;
        grpc::ClientContext c2;
        v1::ListJobsResponse jobs;
        if (!trainer->ListJobs(&c2, v1::ListJobsRequest(), &jobs).ok() ||
            jobs.jobs_size() != kJobs) {
          ++query_failures;
        }
        absl::SleepFor(absl::Milliseconds(5));
      }
    });
  }
  for (std::thread& t : threads) t.join();
  stop_queries.store(true);
  for (std::thread& t : queriers) t.join();
  EXPECT_EQ(query_failures.load(), 0);
  for (int i = 0; i < kJobs; ++i) {
    EXPECT_EQ(finals[i].state(), v1::JOB_STATE_SUCCEEDED) << i;
    EXPECT_THAT(curves[i], SizeIs(kCycles)) << i;
    EXPECT_TRUE(Consecutive(curves[i])) << i;
    grpc::ClientContext context;
    v1::QueryRequest query;
    query.set_model_id(finals[i].model_id());
    v1::Row* row = query.add_inputs();
    for (double v : {3.0, 1.0, 0.1}) row->add_values(v);
    v1::QueryResponse response;
    EXPECT_THAT(Rpc(emulators_->Query(&context, query, &response)), IsOk())
        << i;
  }
}

TEST_F(ServerIntegrationTest, DashedFlagsWork) {
  std::string log;
  ASSERT_NO_FATAL_FAILURE(
      RunWithThreeRunningJobs("--max-running-jobs=3", &log));
  EXPECT_THAT(log, HasSubstr("listening on port"));
  EXPECT_THAT(log, Not(HasSubstr("max_running_jobs")));
}

TEST_F(ServerIntegrationTest, UnderscoreFlagsStillWorkAndLogTheirDeprecation) {
  std::string log;
  ASSERT_NO_FATAL_FAILURE(
      RunWithThreeRunningJobs("--max_running_jobs=3", &log));
  const std::string line =
      "roboemu-server: --max_running_jobs is deprecated, use "
      "--max-running-jobs\n";
  ASSERT_THAT(log, HasSubstr(line));
  // One line for the one use.
  EXPECT_EQ(log.find(line), log.rfind(line));
}

using grpc::health::v1::Health;
using grpc::health::v1::HealthCheckRequest;
using grpc::health::v1::HealthCheckResponse;

// On SIGTERM the health status goes NOT_SERVING first and watchers are
// told; neither an open watch nor an idle connection holds the server for
// its grace period, and a watch the client cancels is no failed call.
TEST_F(ServerIntegrationTest, HealthWatchersSeeNotServingAndExitIsPrompt) {
  ASSERT_NO_FATAL_FAILURE(
      StartServerLoggingTo(dir_.File("server.log"), {"--threads=2"}));
  const std::string address = absl::StrCat("127.0.0.1:", process_->port());
  std::shared_ptr<grpc::Channel> idle =
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials());
  ASSERT_TRUE(idle->WaitForConnected(
      absl::ToChronoTime(absl::Now() + absl::Seconds(10))));
  std::unique_ptr<Health::Stub> health = Health::NewStub(
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  {
    grpc::ClientContext context;
    auto reader = health->Watch(&context, HealthCheckRequest());
    HealthCheckResponse response;
    ASSERT_TRUE(reader->Read(&response));
    EXPECT_EQ(response.status(), HealthCheckResponse::SERVING);
    context.TryCancel();
    while (reader->Read(&response)) {
    }
    reader->Finish();
  }
  grpc::ClientContext context;
  HealthCheckRequest trainer;
  trainer.set_service("roboemu.v1.Trainer");
  auto reader = health->Watch(&context, trainer);
  HealthCheckResponse response;
  ASSERT_TRUE(reader->Read(&response));
  EXPECT_EQ(response.status(), HealthCheckResponse::SERVING);

  const absl::Time start = absl::Now();
  absl::StatusOr<int> code = Terminate();
  const absl::Duration exit_time = absl::Now() - start;
  ASSERT_THAT(code, IsOk());
  EXPECT_EQ(*code, 0);
  EXPECT_LT(exit_time, absl::Seconds(2));
  std::vector<HealthCheckResponse::ServingStatus> after;
  while (reader->Read(&response)) after.push_back(response.status());
  EXPECT_THAT(after, ::testing::ElementsAre(HealthCheckResponse::NOT_SERVING));
  EXPECT_THAT(Rpc(reader->Finish()), IsOk());
  EXPECT_THAT(ReadFile(dir_.File("server.log")),
              Not(HasSubstr("grpc.health.v1.Health/Watch")));
}

TEST_F(ServerIntegrationTest, InvalidRequestsGetTheRightStatus) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const auto start_job = [&](const v1::StartJobRequest& request) {
    return CallRpc(*trainer_, &v1::Trainer::Stub::StartJob, request);
  };
  v1::StartJobRequest request = SmallJob(5);
  request.mutable_options()->set_hidden_units(0);
  EXPECT_THAT(start_job(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "options.hidden_units: must be in [1, 4096], got 0"));
  request = SmallJob(5);
  request.mutable_custom_emulator()->mutable_vehicle()->set_width(-1);
  EXPECT_THAT(start_job(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("custom_emulator.vehicle.width")));
  request = SmallJob(5);
  request.mutable_options()->set_target_rms_pct(std::nan(""));
  EXPECT_THAT(start_job(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("options.target_rms_pct")));
  EXPECT_THAT(CallRpc(*trainer_, &v1::Trainer::Stub::GetJob,
                      WithJobId<v1::GetJobRequest>("job-0000000000000000")),
              StatusIs(absl::StatusCode::kNotFound));
  v1::SimulateDynamicsRequest dynamics;
  v1::Control* control = dynamics.add_controls();
  control->set_go(1);
  control->set_turn(0);
  EXPECT_THAT(
      CallRpc(*simulator_, &v1::Simulator::Stub::SimulateDynamics, dynamics),
      StatusIs(absl::StatusCode::kInvalidArgument,
               StartsWith("controls[0].turn")));
  const std::string id = Start(SmallJob(100000000));
  WaitUntil(
      id, [](const v1::Job& j) { return j.state() == v1::JOB_STATE_RUNNING; });
  EXPECT_THAT(CallRpc(*trainer_, &v1::Trainer::Stub::DeleteJob,
                      WithJobId<v1::DeleteJobRequest>(id)),
              StatusIs(absl::StatusCode::kFailedPrecondition));
  EXPECT_THAT(CallRpc(*emulators_, &v1::Emulators::Stub::Query,
                      WithModelId<v1::QueryRequest>("model-0000000000000000")),
              StatusIs(absl::StatusCode::kNotFound));
  // SIGTERM with a running job still exits 0.
  auto code = Terminate();
  ASSERT_THAT(code, IsOk());
  EXPECT_EQ(*code, 0);
}

}  // namespace
}  // namespace roboemu::testing

#include "server/job_manager.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "api/names.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/in_memory_job_store.h"
#include "tests/testing/fake_training.h"
#include "tests/testing/job_records.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::FakeTraining;
using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::roboemu::testing::StoredCycles;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

v1::StartJobRequest Request(uint64_t seed, int64_t cycles = 5) {
  v1::StartJobRequest request;
  request.set_standard_emulator("en1");
  request.mutable_options()->set_hidden_units(4);
  request.mutable_options()->set_training_patterns(20);
  request.mutable_options()->set_test_patterns(20);
  request.mutable_options()->set_max_cycles(cycles);
  request.mutable_options()->set_seed(seed);
  request.set_display_name("job with seed " + std::to_string(seed));
  return request;
}

class JobManagerTest : public ::testing::Test {
 protected:
  // `shared`: as a replica sharing the store, with fast heartbeats.
  void StartManager(int max_running = 2, int max_queued = 8,
                    int64_t max_stored = 10000, bool shared = false) {
    JobManager::Options options;
    options.replica_id = "replica-me";
    options.shared_store = shared;
    options.heartbeat = absl::Milliseconds(20);
    options.lease = absl::Milliseconds(500);
    options.max_running_jobs = max_running;
    options.max_queued_jobs = max_queued;
    options.max_stored_jobs = max_stored;
    options.max_curve_points_per_job = 1000;
    options.curve_flush_points = 2;
    auto manager =
        JobManager::Create(options, &store_, nullptr, fake_.Function());
    ASSERT_THAT(manager, IsOk());
    manager_ = *std::move(manager);
  }

  std::string Submit(uint64_t seed, int64_t cycles = 5) {
    auto job = manager_->Submit(Request(seed, cycles));
    EXPECT_THAT(job, IsOk());
    if (!job.ok()) return "";
    EXPECT_EQ(job->state, v1::JOB_STATE_QUEUED);
    return job->id;
  }

  // Submits the job of `seed`, which the fake holds in training; returns
  // its id once it is RUNNING.
  std::string SubmitHeld(uint64_t seed, int64_t cycles) {
    fake_.Hold(seed);
    const std::string id = Submit(seed, cycles);
    WaitFor(id, v1::JOB_STATE_RUNNING);
    return id;
  }

  // Waits (10 s at most) until the job reaches `state`.
  JobRecord WaitFor(const std::string& id, v1::JobState state) {
    const absl::Time deadline = absl::Now() + absl::Seconds(10);
    uint64_t seen = manager_->generation();
    while (true) {
      auto job = manager_->Get(id);
      EXPECT_THAT(job, IsOk());
      if (!job.ok() || job->state == state || absl::Now() > deadline) {
        EXPECT_TRUE(job.ok() && job->state == state)
            << id << " never reached " << api::JobStateName(state);
        return job.ok() ? *job : JobRecord();
      }
      seen = manager_->WaitForUpdate(seen, absl::Milliseconds(50));
    }
  }

  // Waits (10 s at most) until the job has run `cycles` cycles.
  void WaitUntilCycle(const std::string& id, int64_t cycles) {
    const absl::Time deadline = absl::Now() + absl::Seconds(10);
    auto job = manager_->Get(id);
    while (job.ok() && job->cycles < cycles && absl::Now() < deadline) {
      absl::SleepFor(absl::Milliseconds(2));
      job = manager_->Get(id);
    }
    ASSERT_THAT(job, IsOk());
    EXPECT_GE(job->cycles, cycles) << id;
  }

  // Submits a job of a million cycles of 1 ms each (a curve point every
  // 1000, within the fixture's limit), checkpointed every
  // `checkpoint_every`; returns it once it has run `cycles` cycles.
  std::optional<JobRecord> StartPacedJob(uint64_t seed,
                                         int64_t checkpoint_every,
                                         int64_t cycles) {
    fake_.Pace(absl::Milliseconds(1));
    v1::StartJobRequest request = Request(seed, 1000000);
    request.mutable_options()->set_report_every(1000);
    request.mutable_options()->set_checkpoint_every(checkpoint_every);
    absl::StatusOr<JobRecord> job = manager_->Submit(request);
    EXPECT_THAT(job, IsOk());
    if (!job.ok()) return std::nullopt;
    WaitUntilCycle(job->id, cycles);
    return *job;
  }

  InMemoryJobStore store_;
  FakeTraining fake_;
  std::unique_ptr<JobManager> manager_;
};

TEST_F(JobManagerTest, QueuedRunningSucceededPublishesModelAndCurve) {
  StartManager();
  const std::string id = Submit(1, 5);
  const JobRecord job = WaitFor(id, v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(job.cycles, 5);
  EXPECT_DOUBLE_EQ(job.train_rms_pct, 20.0);
  EXPECT_DOUBLE_EQ(job.test_rms_pct, 22.0);
  EXPECT_EQ(job.stop_reason, v1::STOP_REASON_MAX_CYCLES);
  EXPECT_EQ(job.display_name, "job with seed 1");
  EXPECT_LE(job.create_time, job.start_time);
  EXPECT_LE(job.start_time, job.end_time);
  ASSERT_FALSE(job.model_id.empty());
  auto model = store_.GetModel(job.model_id);
  ASSERT_THAT(model, IsOk());
  EXPECT_EQ(model->job_id, id);
  EXPECT_THAT(model->emulator, HasSubstr("roboemu-emulator 4"));
  auto curve = store_.ReadCurve(id, 0, 100);
  ASSERT_THAT(curve, IsOk());
  std::vector<int64_t> cycles;
  for (const CycleReport& p : *curve) cycles.push_back(p.cycle);
  EXPECT_THAT(cycles, ElementsAre(1, 2, 3, 4, 5));
}

TEST_F(JobManagerTest, FailingTrainingEndsFailedWithoutModel) {
  StartManager();
  const std::string id = Submit(666);
  const JobRecord job = WaitFor(id, v1::JOB_STATE_FAILED);
  EXPECT_THAT(job.error, HasSubstr("fake training failed"));
  EXPECT_TRUE(job.model_id.empty());
}

TEST_F(JobManagerTest, StopRunningJobKeepsBestWeightsAsModel) {
  StartManager();
  fake_.Hold(7);
  const std::string id = Submit(7, 1000);
  WaitFor(id, v1::JOB_STATE_RUNNING);
  auto stopped = manager_->Stop(id);
  ASSERT_THAT(stopped, IsOk());
  const JobRecord job = WaitFor(id, v1::JOB_STATE_STOPPED);
  EXPECT_EQ(job.stop_reason, v1::STOP_REASON_STOP_REQUESTED);
  EXPECT_FALSE(job.model_id.empty());
  EXPECT_THAT(store_.GetModel(job.model_id), IsOk());
  // Stopping a finished job changes nothing.
  auto again = manager_->Stop(id);
  ASSERT_THAT(again, IsOk());
  EXPECT_EQ(again->state, v1::JOB_STATE_STOPPED);
}

TEST_F(JobManagerTest, StopQueuedJobNeverRunsIt) {
  StartManager(/*max_running=*/1);
  const std::string running = SubmitHeld(1, 1000);
  const std::string queued = Submit(2);
  auto stopped = manager_->Stop(queued);
  ASSERT_THAT(stopped, IsOk());
  EXPECT_EQ(stopped->state, v1::JOB_STATE_STOPPED);
  EXPECT_TRUE(stopped->model_id.empty());
  EXPECT_EQ(manager_->Get(queued)->state, v1::JOB_STATE_STOPPED);
  ASSERT_THAT(manager_->Stop(running), IsOk());
  WaitFor(running, v1::JOB_STATE_STOPPED);
  EXPECT_THAT(fake_.started(), ElementsAre(1));
}

TEST_F(JobManagerTest, RunsInFifoOrderWithBoundedConcurrency) {
  StartManager(/*max_running=*/1);
  for (uint64_t seed : {11, 12, 13, 14}) fake_.Hold(seed);
  std::vector<std::string> ids;
  for (uint64_t seed : {11, 12, 13, 14}) ids.push_back(Submit(seed, 3));
  WaitFor(ids[0], v1::JOB_STATE_RUNNING);
  EXPECT_EQ(manager_->Get(ids[1])->state, v1::JOB_STATE_QUEUED);
  fake_.Release();
  for (const std::string& id : ids) WaitFor(id, v1::JOB_STATE_SUCCEEDED);
  EXPECT_THAT(fake_.started(), ElementsAre(11, 12, 13, 14));
  EXPECT_EQ(fake_.peak_running(), 1);
}

TEST_F(JobManagerTest, RunsUpToMaxRunningAtOnce) {
  StartManager(/*max_running=*/2);
  for (uint64_t seed : {21, 22, 23}) fake_.Hold(seed);
  const std::string a = Submit(21, 3), b = Submit(22, 3), c = Submit(23, 3);
  WaitFor(a, v1::JOB_STATE_RUNNING);
  WaitFor(b, v1::JOB_STATE_RUNNING);
  EXPECT_EQ(manager_->Get(c)->state, v1::JOB_STATE_QUEUED);
  fake_.WaitUntilTraining(2);
  fake_.Release();
  for (const std::string& id : {a, b, c}) WaitFor(id, v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(fake_.peak_running(), 2);
}

TEST_F(JobManagerTest, FullQueueIsResourceExhausted) {
  StartManager(/*max_running=*/1, /*max_queued=*/1);
  const std::string running = SubmitHeld(1, 1000);
  Submit(2);
  EXPECT_THAT(manager_->Submit(Request(3)),
              StatusIs(absl::StatusCode::kResourceExhausted));
  fake_.Release();
}

TEST_F(JobManagerTest, DeleteOnlyFinishedJobs) {
  StartManager(/*max_running=*/1);
  const std::string running = SubmitHeld(1, 3);
  const std::string queued = Submit(2, 3);
  EXPECT_THAT(
      manager_->Delete(running),
      StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("RUNNING")));
  EXPECT_THAT(
      manager_->Delete(queued),
      StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("QUEUED")));
  fake_.Release();
  const JobRecord done = WaitFor(running, v1::JOB_STATE_SUCCEEDED);
  WaitFor(queued, v1::JOB_STATE_SUCCEEDED);
  EXPECT_THAT(manager_->Delete(running), IsOk());
  EXPECT_THAT(manager_->Get(running), StatusIs(absl::StatusCode::kNotFound));
  EXPECT_THAT(manager_->ReadCurve(running, 0, 10),
              StatusIs(absl::StatusCode::kNotFound));
  // The model outlives its job.
  EXPECT_THAT(store_.GetModel(done.model_id), IsOk());
}

TEST_F(JobManagerTest, UnknownIdsAreNotFound) {
  StartManager();
  EXPECT_THAT(manager_->Get("job-x"), StatusIs(absl::StatusCode::kNotFound));
  EXPECT_THAT(manager_->Stop("job-x"), StatusIs(absl::StatusCode::kNotFound));
  EXPECT_THAT(manager_->Delete("job-x"), StatusIs(absl::StatusCode::kNotFound));
}

TEST_F(JobManagerTest, InvalidRequestIsRejectedBeforeQueueing) {
  StartManager();
  v1::StartJobRequest request = Request(1);
  request.mutable_options()->set_hidden_units(0);
  EXPECT_THAT(manager_->Submit(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("options.hidden_units")));
  auto jobs = manager_->List(std::nullopt, ListCursor(), 10);
  ASSERT_THAT(jobs, IsOk());
  EXPECT_TRUE(jobs->empty());
}

TEST_F(JobManagerTest, RecoveryInterruptsRunningAndRequeuesQueuedJobs) {
  JobRecord running;
  running.id = "job-running";
  running.state = v1::JOB_STATE_RUNNING;
  JobRecord queued;
  queued.id = "job-queued";
  queued.state = v1::JOB_STATE_QUEUED;
  queued.request = Request(31, 3).SerializeAsString();
  JobRecord done;
  done.id = "job-done";
  done.state = v1::JOB_STATE_SUCCEEDED;
  for (const JobRecord& job : {running, queued, done}) {
    ASSERT_THAT(store_.CreateJob(job), IsOk());
  }
  StartManager();
  EXPECT_EQ(manager_->Get("job-running")->state, v1::JOB_STATE_INTERRUPTED);
  EXPECT_EQ(manager_->Get("job-done")->state, v1::JOB_STATE_SUCCEEDED);
  // The queued job loses nothing: it runs.
  const JobRecord ran = WaitFor("job-queued", v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(ran.cycles, 3);
  EXPECT_FALSE(ran.model_id.empty());
  EXPECT_THAT(fake_.started(), ElementsAre(31));
}

TEST_F(JobManagerTest, RecoveryFailsAQueuedJobWhoseRequestIsUnreadable) {
  JobRecord queued;
  queued.id = "job-garbled";
  queued.state = v1::JOB_STATE_QUEUED;
  queued.request = "\xff\xff";
  ASSERT_THAT(store_.CreateJob(queued), IsOk());
  StartManager();
  // A runner claims it, finds the request unreadable and fails it.
  const JobRecord failed = WaitFor("job-garbled", v1::JOB_STATE_FAILED);
  EXPECT_EQ(failed.state, v1::JOB_STATE_FAILED);
  EXPECT_THAT(failed.error, HasSubstr("unreadable request"));
  EXPECT_TRUE(fake_.started().empty());
}

TEST_F(JobManagerTest, ShutdownInterruptsRunningKeepsQueuedRefusesNew) {
  StartManager(/*max_running=*/1);
  const std::string running = SubmitHeld(1, 1000);
  const std::string queued = Submit(2);
  manager_->Shutdown(absl::Now() + absl::Seconds(10));
  EXPECT_TRUE(manager_->shutting_down());
  const JobRecord interrupted = *manager_->Get(running);
  EXPECT_EQ(interrupted.state, v1::JOB_STATE_INTERRUPTED);
  EXPECT_THAT(interrupted.error, HasSubstr("shut down"));
  EXPECT_THAT(interrupted.error, HasSubstr("from cycle 0"));
  EXPECT_TRUE(interrupted.model_id.empty());
  EXPECT_EQ(manager_->Get(queued)->state, v1::JOB_STATE_QUEUED);
  EXPECT_THAT(manager_->Submit(Request(3)),
              StatusIs(absl::StatusCode::kUnavailable));
  manager_->Shutdown(absl::Now());  // idempotent
  EXPECT_THAT(fake_.started(), ElementsAre(1));

  // The next manager runs the queued job; the interrupted one resumes from
  // cycle 0 with its curve reset.
  fake_.Release();
  manager_.reset();
  StartManager(/*max_running=*/1);
  EXPECT_EQ(WaitFor(queued, v1::JOB_STATE_SUCCEEDED).cycles, 5);
  ASSERT_THAT(manager_->Resume(running), IsOk());
  const JobRecord done = WaitFor(running, v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(done.cycles, 1000);
  const std::vector<int64_t> cycles = StoredCycles(&store_, running);
  ASSERT_EQ(cycles.size(), 1000u);
  EXPECT_EQ(cycles.front(), 1);
  EXPECT_EQ(cycles.back(), 1000);
}

TEST_F(JobManagerTest, ShutdownLetsARunningJobReachADueCheckpoint) {
  StartManager();
  // At ~1000 cycles/s the next checkpoint is due within 20 ms.
  const std::optional<JobRecord> job = StartPacedJob(41, 20, 30);
  ASSERT_TRUE(job.has_value());
  const int64_t at_shutdown = manager_->Get(job->id)->cycles;
  manager_->Shutdown(absl::Now() + absl::Seconds(20));
  const JobRecord interrupted = *manager_->Get(job->id);
  EXPECT_EQ(interrupted.state, v1::JOB_STATE_INTERRUPTED);
  auto checkpoint = store_.GetCheckpoint(job->id);
  ASSERT_THAT(checkpoint, IsOk());
  EXPECT_EQ(checkpoint->cycle % 20, 0);
  EXPECT_GE(checkpoint->cycle, at_shutdown);
  // The first checkpoint due after Shutdown began: within 20 cycles of it,
  // plus however long this thread waited for a core on a loaded machine
  // (a second here). Running on to the deadline would reach ~20,000.
  EXPECT_LT(checkpoint->cycle, at_shutdown + 1000);
  EXPECT_THAT(interrupted.error,
              HasSubstr(absl::StrCat("from cycle ", checkpoint->cycle)));
  EXPECT_TRUE(interrupted.model_id.empty());

  // Resumed by the next manager, it continues after that checkpoint.
  manager_.reset();
  StartManager();
  auto resumed = manager_->Resume(job->id);
  ASSERT_THAT(resumed, IsOk());
  EXPECT_EQ(resumed->cycles, checkpoint->cycle);
  WaitUntilCycle(job->id, checkpoint->cycle + 1);
  EXPECT_EQ(fake_.resumed_from().back(),
            absl::StrCat("ckpt:", checkpoint->cycle));
  ASSERT_THAT(manager_->Stop(job->id), IsOk());
  WaitFor(job->id, v1::JOB_STATE_STOPPED);
}

TEST_F(JobManagerTest, ShutdownStopsAtOnceWhenNoCheckpointIsDueInTime) {
  StartManager();
  const std::optional<JobRecord> job = StartPacedJob(42, 900000, 10);
  ASSERT_TRUE(job.has_value());
  const absl::Time start = absl::Now();
  manager_->Shutdown(start + absl::Seconds(20));
  // One cycle to stop, not the 15 minutes to the checkpoint.
  EXPECT_LT(absl::Now() - start, absl::Seconds(5));
  const JobRecord interrupted = *manager_->Get(job->id);
  EXPECT_EQ(interrupted.state, v1::JOB_STATE_INTERRUPTED);
  EXPECT_THAT(interrupted.error, HasSubstr("from cycle 0"));
  EXPECT_THAT(store_.GetCheckpoint(job->id),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_F(JobManagerTest, ShutdownLeavesAJobStoppedOnRequestStopped) {
  StartManager();
  fake_.Hold(51);
  const std::string id = Submit(51, 1000);
  WaitFor(id, v1::JOB_STATE_RUNNING);
  ASSERT_THAT(manager_->Stop(id), IsOk());
  manager_->Shutdown(absl::Now() + absl::Seconds(10));
  const JobRecord stopped = *manager_->Get(id);
  EXPECT_EQ(stopped.state, v1::JOB_STATE_STOPPED);
  EXPECT_FALSE(stopped.model_id.empty());
}

TEST_F(JobManagerTest, WaitForUpdateReturnsOnNewsOrTimeout) {
  StartManager();
  const uint64_t before = manager_->generation();
  // Nothing happens: returns after the timeout with the same generation.
  EXPECT_EQ(manager_->WaitForUpdate(before, absl::Milliseconds(20)), before);
  Submit(1, 2);
  EXPECT_GT(manager_->WaitForUpdate(before, absl::Seconds(10)), before);
}

TEST_F(JobManagerTest, CheckpointsReplaceThePreviousAndGoWhenTheJobEnds) {
  StartManager();
  fake_.HoldAfter(5);
  fake_.Hold(9);
  v1::StartJobRequest request = Request(9, 100);
  request.mutable_options()->set_checkpoint_every(2);
  auto job = manager_->Submit(request);
  ASSERT_THAT(job, IsOk());
  // Held before cycle 6: the checkpoints of cycles 2 and 4 were taken.
  const absl::Time deadline = absl::Now() + absl::Seconds(10);
  absl::StatusOr<CheckpointRecord> checkpoint = store_.GetCheckpoint(job->id);
  while ((!checkpoint.ok() || checkpoint->cycle < 4) &&
         absl::Now() < deadline) {
    absl::SleepFor(absl::Milliseconds(5));
    checkpoint = store_.GetCheckpoint(job->id);
  }
  ASSERT_THAT(checkpoint, IsOk());
  EXPECT_EQ(checkpoint->cycle, 4);
  EXPECT_EQ(checkpoint->data, "ckpt:4");
  // Every point up to the checkpoint is stored before it.
  const std::vector<int64_t> cycles = StoredCycles(&store_, job->id);
  ASSERT_GE(cycles.size(), 4u);
  EXPECT_EQ(cycles[3], 4);
  ASSERT_THAT(manager_->Stop(job->id), IsOk());
  WaitFor(job->id, v1::JOB_STATE_STOPPED);
  EXPECT_THAT(store_.GetCheckpoint(job->id),
              StatusIs(absl::StatusCode::kNotFound));
}

// A job the previous process was running, with its curve to cycle 6 and a
// checkpoint of cycle 4, as a crash leaves them.
void StoreCrashedJob(JobStore* store, const std::string& id,
                     bool with_checkpoint) {
  JobRecord record;
  record.id = id;
  record.state = v1::JOB_STATE_RUNNING;
  record.request = Request(5, 10).SerializeAsString();
  record.create_time = absl::FromUnixSeconds(1000);
  record.cycles = 6;
  ASSERT_THAT(store->CreateJob(record), IsOk());
  std::vector<CycleReport> points(6);
  for (int i = 0; i < 6; ++i) points[i].cycle = i + 1;
  ASSERT_THAT(store->AppendCurve(id, points), IsOk());
  if (with_checkpoint) {
    CheckpointRecord checkpoint;
    checkpoint.job_id = id;
    checkpoint.cycle = 4;
    checkpoint.data = "ckpt:4";
    ASSERT_THAT(store->PutCheckpoint(checkpoint), IsOk());
  }
}

TEST_F(JobManagerTest, ResumeContinuesAnInterruptedJobFromItsCheckpoint) {
  ASSERT_NO_FATAL_FAILURE(StoreCrashedJob(&store_, "job-crashed", true));
  StartManager();
  ASSERT_EQ(manager_->Get("job-crashed")->state, v1::JOB_STATE_INTERRUPTED);
  auto resumed = manager_->Resume("job-crashed");
  ASSERT_THAT(resumed, IsOk());
  EXPECT_EQ(resumed->id, "job-crashed");
  EXPECT_EQ(resumed->state, v1::JOB_STATE_QUEUED);
  EXPECT_TRUE(resumed->error.empty());
  const JobRecord done = WaitFor("job-crashed", v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(done.cycles, 10);
  EXPECT_FALSE(done.model_id.empty());
  EXPECT_THAT(fake_.resumed_from(), ElementsAre("ckpt:4"));
  // Points 5 and 6 of the first run were dropped and recomputed once.
  EXPECT_THAT(StoredCycles(&store_, "job-crashed"),
              ElementsAre(1, 2, 3, 4, 5, 6, 7, 8, 9, 10));
  EXPECT_THAT(store_.GetCheckpoint("job-crashed"),
              StatusIs(absl::StatusCode::kNotFound));
  // Finished now: no second resume.
  EXPECT_THAT(
      manager_->Resume("job-crashed"),
      StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("SUCCEEDED")));
}

TEST_F(JobManagerTest, ResumeWithoutACheckpointStartsOverFromCycleZero) {
  ASSERT_NO_FATAL_FAILURE(StoreCrashedJob(&store_, "job-bare", false));
  // The figures of the first run, which the new one replaces.
  JobRecord crashed = *store_.GetJob("job-bare");
  crashed.train_rms_pct = 5.0;
  crashed.test_rms_pct = 6.0;
  crashed.elapsed_seconds = 7.0;
  ASSERT_THAT(store_.UpdateJob(crashed), IsOk());
  StartManager(/*max_running=*/1);
  auto resumed = manager_->Resume("job-bare");
  ASSERT_THAT(resumed, IsOk());
  EXPECT_EQ(resumed->state, v1::JOB_STATE_QUEUED);
  EXPECT_EQ(resumed->cycles, 0);
  EXPECT_EQ(resumed->train_rms_pct, 0.0);
  EXPECT_EQ(resumed->test_rms_pct, 0.0);
  EXPECT_EQ(resumed->elapsed_seconds, 0.0);
  const JobRecord done = WaitFor("job-bare", v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(done.cycles, 10);
  EXPECT_THAT(fake_.resumed_from(), ElementsAre(""));
  // The first run's points 1..6 were dropped; the new run wrote each once.
  EXPECT_THAT(StoredCycles(&store_, "job-bare"),
              ElementsAre(1, 2, 3, 4, 5, 6, 7, 8, 9, 10));
}

TEST_F(JobManagerTest, ResumeNeedsAnInterruptedJob) {
  StartManager(/*max_running=*/1);
  EXPECT_THAT(manager_->Resume("job-unknown"),
              StatusIs(absl::StatusCode::kNotFound));
  const std::string running = SubmitHeld(1, 1000);
  EXPECT_THAT(
      manager_->Resume(running),
      StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("RUNNING")));
  fake_.Release();
  ASSERT_THAT(manager_->Stop(running), IsOk());
}

TEST_F(JobManagerTest, StoredJobsLimitCountsEveryJobUntilDeleted) {
  StartManager(/*max_running=*/2, /*max_queued=*/8, /*max_stored=*/2);
  const std::string a = Submit(1, 2), b = Submit(2, 2);
  EXPECT_THAT(manager_->Submit(Request(3)),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("max_stored_jobs (2)")));
  WaitFor(a, v1::JOB_STATE_SUCCEEDED);
  // Finished jobs still count; deleting one makes room for one.
  EXPECT_THAT(manager_->Submit(Request(3)),
              StatusIs(absl::StatusCode::kResourceExhausted));
  ASSERT_THAT(manager_->Delete(a), IsOk());
  EXPECT_THAT(manager_->Submit(Request(3)), IsOk());
  WaitFor(b, v1::JOB_STATE_SUCCEEDED);
}

TEST_F(JobManagerTest, CurvePointLimitRejectsTooFineReports) {
  StartManager();  // max_curve_points_per_job = 1000
  v1::StartJobRequest request = Request(1, 5000);
  request.mutable_options()->set_report_every(4);  // 1250 points
  EXPECT_THAT(manager_->Submit(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("options.report_every")));
  request.mutable_options()->set_report_every(5);  // exactly 1000
  EXPECT_THAT(manager_->Submit(request), IsOk());
}

// Found by the start_job fuzzer: max_cycles near INT64_MAX overflowed the
// ceiling division and the limit check passed a negative point count.
TEST_F(JobManagerTest, CurvePointLimitHoldsForHugeMaxCycles) {
  StartManager();  // max_curve_points_per_job = 1000
  v1::StartJobRequest request = Request(1);
  request.mutable_options()->set_max_cycles(
      std::numeric_limits<int64_t>::max());
  request.mutable_options()->set_report_every(1);
  // ceil((2^63 - 1) / 1000) = 9223372036854776.
  EXPECT_THAT(manager_->Submit(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("use report_every >= 9223372036854776")));
}

TEST_F(JobManagerTest, ActivityCountsRunningAndQueuedJobs) {
  StartManager(/*max_running=*/1);
  fake_.HoldAfter(3);
  fake_.Hold(1);
  const std::string running = Submit(1, 1000);
  Submit(2);
  WaitFor(running, v1::JOB_STATE_RUNNING);
  const absl::Time deadline = absl::Now() + absl::Seconds(10);
  JobManager::Activity activity = manager_->CurrentActivity();
  while (activity.cycles_per_second == 0 && absl::Now() < deadline) {
    absl::SleepFor(absl::Milliseconds(5));
    activity = manager_->CurrentActivity();
  }
  EXPECT_EQ(activity.running_jobs, 1);
  EXPECT_EQ(activity.queued_jobs, 1);
  EXPECT_GT(activity.cycles_per_second, 0.0);
  fake_.Release();
}

TEST(JobManagerCreateTest, RejectsBadOptions) {
  InMemoryJobStore store;
  FakeTraining fake;
  JobManager::Options options;
  options.max_running_jobs = 0;
  EXPECT_THAT(JobManager::Create(options, &store, nullptr, fake.Function()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("max_running_jobs")));
}

// The kinds of a job's history, in order.
std::vector<std::string> EventKinds(JobStore* store, const std::string& id) {
  std::vector<std::string> kinds;
  for (const JobEvent& event : *store->ListJobEvents(id)) {
    kinds.push_back(
        absl::StrCat(event.kind, " ", event.attempt, " ", event.replica_id));
  }
  return kinds;
}

TEST_F(JobManagerTest, TakesOverAnExpiredLeaseFromItsCheckpoint) {
  ASSERT_NO_FATAL_FAILURE(StoreCrashedJob(&store_, "job-orphan", true));
  // StoreCrashedJob's job is RUNNING unclaimed: queue it and let a replica
  // that then dies claim it (its lease ends at once).
  JobRecord queued = *store_.GetJob("job-orphan");
  queued.state = v1::JOB_STATE_QUEUED;
  ASSERT_THAT(store_.UpdateJob(queued), IsOk());
  ASSERT_THAT(
      store_.ClaimNextQueuedJob("replica-dead", absl::Now(), absl::Now()),
      IsOk());
  StartManager(2, 8, 10000, /*shared=*/true);
  const JobRecord done = WaitFor("job-orphan", v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(done.cycles, 10);
  EXPECT_EQ(done.attempt, 2);
  EXPECT_THAT(fake_.resumed_from(), ElementsAre("ckpt:4"));
  EXPECT_THAT(StoredCycles(&store_, "job-orphan"),
              ElementsAre(1, 2, 3, 4, 5, 6, 7, 8, 9, 10));
  EXPECT_THAT(EventKinds(&store_, "job-orphan"),
              ElementsAre("claimed 1 replica-dead", "requeued 1 ",
                          "claimed 2 replica-me", "finished 2 "));
}

TEST_F(JobManagerTest, SharedStartLeavesOtherReplicasJobsAndShutdownHandsBack) {
  JobRecord theirs;
  theirs.id = "job-theirs";
  theirs.request = Request(7).SerializeAsString();
  ASSERT_THAT(store_.CreateJob(theirs), IsOk());
  ASSERT_THAT(store_.ClaimNextQueuedJob(
                  "replica-alive", absl::Now() + absl::Hours(1), absl::Now()),
              IsOk());
  StartManager(1, 8, 10000, /*shared=*/true);
  const std::string mine = SubmitHeld(1, 1000);
  const std::string waiting = Submit(2);
  manager_->Shutdown(absl::Now() + absl::Seconds(10));
  // Nothing interrupted: the other replica keeps its job, this one's go
  // back to the queue for the next replica.
  EXPECT_EQ(manager_->Get("job-theirs")->state, v1::JOB_STATE_RUNNING);
  const JobRecord released = *manager_->Get(mine);
  EXPECT_EQ(released.state, v1::JOB_STATE_QUEUED);
  EXPECT_TRUE(released.model_id.empty());
  EXPECT_EQ(manager_->Get(waiting)->state, v1::JOB_STATE_QUEUED);
}

TEST_F(JobManagerTest, ALostLeaseStopsTheRunWithoutWriting) {
  StartManager(1, 8, 10000, /*shared=*/true);
  fake_.HoldAfter(3);
  const std::string id = SubmitHeld(1, 1000);
  // Another replica takes the job over (as if this one had stalled); this
  // one's heartbeat may renew the lease in between: expire it till it goes.
  for (int i = 0; i < 100 && manager_->Get(id)->state != v1::JOB_STATE_QUEUED;
       ++i) {
    store_.RenewLease(id, 1, absl::InfinitePast()).IgnoreError();
    store_.RequeueExpiredLeases(absl::Now()).IgnoreError();
  }
  auto taken = store_.ClaimNextQueuedJob(
      "replica-other", absl::Now() + absl::Hours(1), absl::Now());
  ASSERT_THAT(taken, IsOk());
  ASSERT_TRUE(taken->has_value());
  // The heartbeat finds the claim gone: the run ends, nothing written.
  const absl::Time deadline = absl::Now() + absl::Seconds(10);
  while (manager_->CurrentActivity().running_jobs > 0 &&
         absl::Now() < deadline) {
    absl::SleepFor(absl::Milliseconds(5));
  }
  EXPECT_EQ(manager_->CurrentActivity().running_jobs, 0);
  const JobRecord job = *manager_->Get(id);
  EXPECT_EQ(job.state, v1::JOB_STATE_RUNNING);
  EXPECT_EQ(job.replica_id, "replica-other");
  EXPECT_EQ(job.attempt, 2);
  EXPECT_TRUE(job.model_id.empty());
  EXPECT_THAT(StoredCycles(&store_, id), ::testing::IsEmpty());
}

TEST_F(JobManagerTest, AStopRequestInTheStoreReachesTheRunAtItsHeartbeat) {
  StartManager(1, 8, 10000, /*shared=*/true);
  const std::string id = SubmitHeld(1, 1000);
  // Another replica's StopJob.
  ASSERT_THAT(store_.RequestStop(id), IsOk());
  const JobRecord stopped = WaitFor(id, v1::JOB_STATE_STOPPED);
  EXPECT_EQ(stopped.error, "stopped on request");
  EXPECT_FALSE(stopped.model_id.empty());
}

}  // namespace
}  // namespace roboemu::server

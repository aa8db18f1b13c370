#include "server/job_manager.h"

#include <cstdio>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "core/status_macros.h"
#include "core/trained_emulator.h"
#include "server/model_registry.h"

namespace roboemu::server {
namespace {

void LogTransition(const JobRecord& job, absl::string_view detail) {
  std::fprintf(stderr, "job %s %s%s%s\n", job.id.c_str(),
               std::string(JobStateName(job.state)).c_str(),
               detail.empty() ? "" : ": ", std::string(detail).c_str());
}

// Truncated to the store's resolution so page tokens compare exactly.
absl::Time NowMicros() {
  return absl::FromUnixMicros(absl::ToUnixMicros(absl::Now()));
}

}  // namespace

absl::string_view JobStateName(v1::JobState state) {
  switch (state) {
    case v1::JOB_STATE_QUEUED:
      return "QUEUED";
    case v1::JOB_STATE_RUNNING:
      return "RUNNING";
    case v1::JOB_STATE_SUCCEEDED:
      return "SUCCEEDED";
    case v1::JOB_STATE_STOPPED:
      return "STOPPED";
    case v1::JOB_STATE_FAILED:
      return "FAILED";
    case v1::JOB_STATE_INTERRUPTED:
      return "INTERRUPTED";
    default:
      return "UNSPECIFIED";
  }
}

bool IsTerminal(v1::JobState state) {
  return state == v1::JOB_STATE_SUCCEEDED || state == v1::JOB_STATE_STOPPED ||
         state == v1::JOB_STATE_FAILED || state == v1::JOB_STATE_INTERRUPTED;
}

absl::StatusOr<std::unique_ptr<JobManager>> JobManager::Create(
    const Options& options, JobStore* store, ThreadPool* pool,
    TrainFunction train) {
  if (options.max_running_jobs < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "max_running_jobs: must be >= 1, got ", options.max_running_jobs));
  }
  if (options.max_queued_jobs < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "max_queued_jobs: must be >= 0, got ", options.max_queued_jobs));
  }
  if (options.curve_flush_points < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "curve_flush_points: must be >= 1, got ", options.curve_flush_points));
  }
  if (store == nullptr || !train) {
    return absl::InvalidArgumentError(
        "JobManager: store and train are required");
  }
  ASSIGN_OR_RETURN(
      const int interrupted,
      store->InterruptUnfinishedJobs(
          NowMicros(), "the server stopped while the job was unfinished"));
  if (interrupted > 0) {
    std::fprintf(stderr, "recovery: %d unfinished job(s) marked INTERRUPTED\n",
                 interrupted);
  }
  std::unique_ptr<JobManager> manager(
      new JobManager(options, store, pool, std::move(train)));
  for (int i = 0; i < options.max_running_jobs; ++i) {
    manager->runners_.emplace_back([m = manager.get()] { m->RunnerLoop(); });
  }
  return manager;
}

JobManager::JobManager(const Options& options, JobStore* store,
                       ThreadPool* pool, TrainFunction train)
    : options_(options), store_(store), pool_(pool), train_(std::move(train)) {}

JobManager::~JobManager() { Shutdown(); }

absl::Time JobManager::NextCreateTime() {
  // Strictly increasing, so "newest first" is the submission order.
  absl::Time now = NowMicros();
  if (now <= last_create_time_) now = last_create_time_ + absl::Microseconds(1);
  last_create_time_ = now;
  return now;
}

absl::Status JobManager::CheckLimits(const TrainingOptions& options) const {
  if (options.hidden_units > options_.max_hidden_units) {
    return absl::InvalidArgumentError(absl::StrCat(
        "options.hidden_units: must be <= ", options_.max_hidden_units,
        " (the server's max_hidden_units), got ", options.hidden_units));
  }
  for (const auto& [name, value] :
       {std::pair<const char*, int>{"training_patterns",
                                    options.training_patterns},
        std::pair<const char*, int>{"test_patterns", options.test_patterns}}) {
    if (value > options_.max_patterns_per_set) {
      return absl::InvalidArgumentError(absl::StrCat(
          "options.", name, ": must be <= ", options_.max_patterns_per_set,
          " (the server's max_patterns_per_set), got ", value));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<JobRecord> JobManager::Submit(
    const v1::StartJobRequest& request) {
  ASSIGN_OR_RETURN(ResolvedJob resolved, ResolveStartJobRequest(request));
  RETURN_IF_ERROR(CheckLimits(resolved.options));
  auto job = std::make_shared<ActiveJob>();
  job->resolved = std::move(resolved);
  JobRecord queued;  // a copy: a runner may take the job as soon as mu_ is free
  {
    absl::MutexLock lock(&mu_);
    if (shutting_down_)
      return absl::UnavailableError("the server is shutting down");
    if (static_cast<int>(queue_.size()) >= options_.max_queued_jobs) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "job queue is full (", options_.max_queued_jobs, " jobs waiting)"));
    }
    JobRecord& record = job->record;
    record.id = ids_.Next("job");
    record.display_name = request.display_name();
    record.request = request.SerializeAsString();
    record.state = v1::JOB_STATE_QUEUED;
    record.create_time = NextCreateTime();
    RETURN_IF_ERROR(store_->CreateJob(record));
    active_[record.id] = job;
    queue_.push_back(job);
    work_cv_.Signal();
    BumpLocked();
    queued = record;
    // Under mu_, so the QUEUED line precedes the runner's RUNNING line.
    LogTransition(queued, "");
  }
  return queued;
}

void JobManager::RunnerLoop() {
  while (true) {
    std::shared_ptr<ActiveJob> job;
    JobRecord started;
    {
      absl::MutexLock lock(&mu_);
      // A CondVar rather than Await: the condition then runs only on the
      // waiting thread, never inside another thread's Unlock.
      while (!shutting_down_ && queue_.empty()) work_cv_.Wait(&mu_);
      if (shutting_down_) return;
      job = queue_.front();
      queue_.pop_front();
      job->running = true;
      job->record.state = v1::JOB_STATE_RUNNING;
      job->record.start_time = NowMicros();
      absl::Status status = store_->UpdateJob(job->record);
      if (!status.ok()) {
        std::fprintf(stderr, "job %s: store: %s\n", job->record.id.c_str(),
                     status.ToString().c_str());
      }
      BumpLocked();
      started = job->record;
    }
    LogTransition(started, "");
    Run(job, started);
  }
}

void JobManager::Run(const std::shared_ptr<ActiveJob>& job, JobRecord record) {
  std::vector<CycleReport> pending;
  absl::Time last_flush = absl::Now();
  absl::Status store_status;
  auto flush = [&] {
    if (pending.empty()) return;
    absl::Status status = store_->AppendCurve(record.id, pending);
    const CycleReport& last = pending.back();
    record.cycles = last.cycle;
    record.train_rms_pct = last.train_rms_pct;
    record.test_rms_pct = last.test_rms_pct;
    record.elapsed_seconds = last.elapsed_seconds;
    if (status.ok()) status = store_->UpdateJob(record);
    if (!status.ok() && store_status.ok()) store_status = status;
    pending.clear();
    last_flush = absl::Now();
    Bump();
  };
  ProgressCallback progress = [&](const CycleReport& point) {
    pending.push_back(point);
    if (static_cast<int>(pending.size()) >= options_.curve_flush_points ||
        absl::Now() - last_flush >= options_.curve_flush_interval) {
      flush();
    }
  };
  absl::StatusOr<TrainingResult> result = train_(
      job->resolved.spec, job->resolved.options, pool_, progress, &job->stop);
  flush();

  record.end_time = NowMicros();
  if (result.ok() && !store_status.ok()) result = store_status;
  if (!result.ok()) {
    record.state = v1::JOB_STATE_FAILED;
    record.error = result.status().ToString();
    Finish(job, std::move(record), nullptr);
    return;
  }
  absl::StatusOr<std::shared_ptr<const TrainedEmulator>> emulator =
      TrainedEmulator::Create(job->resolved.spec, result->network);
  if (!emulator.ok()) {
    record.state = v1::JOB_STATE_FAILED;
    record.error =
        absl::StrCat("publishing the model: ", emulator.status().ToString());
    Finish(job, std::move(record), nullptr);
    return;
  }
  record.cycles = result->cycles;
  record.train_rms_pct = result->train_rms_pct;
  record.test_rms_pct = result->test_rms_pct;
  record.elapsed_seconds = result->elapsed_seconds;
  record.stop_reason = StopReasonToProto(result->stop_reason);
  record.state = result->stop_reason == StopReason::kStopRequested
                     ? v1::JOB_STATE_STOPPED
                     : v1::JOB_STATE_SUCCEEDED;
  if (record.state == v1::JOB_STATE_STOPPED) {
    absl::MutexLock lock(&mu_);
    record.error = job->stopped_by_shutdown ? "stopped by server shutdown"
                                            : "stopped on request";
  }

  v1::Model metadata = DescribeEmulator(**emulator);
  metadata.set_display_name(record.display_name);
  metadata.set_algorithm(AlgorithmToProto(job->resolved.options.algorithm));
  metadata.set_preset(job->resolved.preset);
  metadata.set_train_rms_pct(result->train_rms_pct);
  metadata.set_test_rms_pct(result->test_rms_pct);
  for (Eigen::Index i = 0; i < result->test_rms_pct_per_output.size(); ++i) {
    metadata.add_test_rms_pct_per_output(result->test_rms_pct_per_output(i));
  }
  metadata.set_cycles(result->cycles);
  metadata.set_wall_seconds(result->elapsed_seconds);
  ModelRecord model;
  model.id = ids_.Next("model");
  model.job_id = record.id;
  model.create_time = record.end_time;
  model.metadata = metadata.SerializeAsString();
  model.emulator = (*emulator)->Serialize();
  record.model_id = model.id;
  Finish(job, std::move(record), &model);
}

void JobManager::Finish(const std::shared_ptr<ActiveJob>& job, JobRecord record,
                        const ModelRecord* model) {
  absl::Status status = store_->FinishJob(record, model);
  if (!status.ok()) {
    // The record must still leave RUNNING: retry without the model.
    record.state = v1::JOB_STATE_FAILED;
    record.error = absl::StrCat("store: ", status.ToString());
    record.model_id.clear();
    absl::Status retry = store_->UpdateJob(record);
    if (!retry.ok()) {
      std::fprintf(stderr, "job %s: store: %s\n", record.id.c_str(),
                   retry.ToString().c_str());
    }
  }
  LogTransition(record, record.error);
  absl::MutexLock lock(&mu_);
  job->record = record;
  active_.erase(record.id);
  BumpLocked();
}

absl::StatusOr<JobRecord> JobManager::Stop(absl::string_view id) {
  JobRecord stopped;
  {
    absl::MutexLock lock(&mu_);
    auto it = active_.find(id);
    if (it == active_.end()) return store_->GetJob(id);
    std::shared_ptr<ActiveJob> job = it->second;
    if (job->running) {
      job->stop.store(true);
      return store_->GetJob(id);
    }
    for (auto q = queue_.begin(); q != queue_.end(); ++q) {
      if (*q == job) {
        queue_.erase(q);
        break;
      }
    }
    job->record.state = v1::JOB_STATE_STOPPED;
    job->record.end_time = NowMicros();
    job->record.error = "stopped before it started";
    RETURN_IF_ERROR(store_->UpdateJob(job->record));
    active_.erase(it);
    BumpLocked();
    stopped = job->record;
  }
  LogTransition(stopped, stopped.error);
  return stopped;
}

absl::StatusOr<JobRecord> JobManager::Get(absl::string_view id) {
  return store_->GetJob(id);
}

absl::Status JobManager::Delete(absl::string_view id) {
  absl::MutexLock lock(&mu_);
  auto it = active_.find(id);
  if (it != active_.end()) {
    return absl::FailedPreconditionError(
        absl::StrCat("job ", id, " is ",
                     JobStateName(it->second->running ? v1::JOB_STATE_RUNNING
                                                      : v1::JOB_STATE_QUEUED),
                     "; stop it first"));
  }
  RETURN_IF_ERROR(store_->DeleteJob(id));
  BumpLocked();
  return absl::OkStatus();
}

absl::StatusOr<std::vector<JobRecord>> JobManager::List(
    std::optional<v1::JobState> state, const ListCursor& after, int limit) {
  return store_->ListJobs(state, after, limit);
}

absl::StatusOr<std::vector<CycleReport>> JobManager::ReadCurve(
    absl::string_view id, int64_t from_cycle, int limit) {
  return store_->ReadCurve(id, from_cycle, limit);
}

void JobManager::Bump() {
  absl::MutexLock lock(&mu_);
  BumpLocked();
}

void JobManager::BumpLocked() {
  ++generation_;
  update_cv_.SignalAll();
}

uint64_t JobManager::generation() {
  absl::MutexLock lock(&mu_);
  return generation_;
}

uint64_t JobManager::WaitForUpdate(uint64_t seen, absl::Duration timeout) {
  const absl::Time deadline = absl::Now() + timeout;
  absl::MutexLock lock(&mu_);
  while (generation_ == seen && !shutting_down_) {
    if (update_cv_.WaitWithDeadline(&mu_, deadline)) break;
  }
  return generation_;
}

void JobManager::Shutdown() {
  std::vector<JobRecord> interrupted;
  {
    absl::MutexLock lock(&mu_);
    if (joined_) return;
    shutting_down_ = true;
    for (auto& [id, job] : active_) {
      if (job->running) {
        job->stopped_by_shutdown = true;
        job->stop.store(true);
      }
    }
    for (const std::shared_ptr<ActiveJob>& job : queue_) {
      job->record.state = v1::JOB_STATE_INTERRUPTED;
      job->record.end_time = NowMicros();
      job->record.error = "the server shut down before the job started";
      absl::Status status = store_->UpdateJob(job->record);
      if (!status.ok()) {
        std::fprintf(stderr, "job %s: store: %s\n", job->record.id.c_str(),
                     status.ToString().c_str());
      }
      interrupted.push_back(job->record);
      active_.erase(job->record.id);
    }
    queue_.clear();
    work_cv_.SignalAll();
    BumpLocked();
  }
  for (const JobRecord& record : interrupted)
    LogTransition(record, record.error);
  for (std::thread& runner : runners_) runner.join();
  absl::MutexLock lock(&mu_);
  joined_ = true;
}

}  // namespace roboemu::server

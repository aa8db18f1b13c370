#include "server/job_manager.h"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "api/names.h"
#include "api/text_fields.h"
#include "api/training_conversions.h"
#include "core/base/status_macros.h"
#include "server/curve_writer.h"
#include "server/log.h"
#include "server/model_record_builder.h"

namespace roboemu::server {
namespace {

// The state as log lines and error messages spell it ("RUNNING").
std::string StateWord(v1::JobState state) {
  return absl::AsciiStrToUpper(api::JobStateName(state));
}

// One "job_finished" line (or "job_failed" for FAILED) with the figures.
void LogFinished(const JobRecord& job) {
  if (job.state == v1::JOB_STATE_FAILED) {
    LogLine("job_failed")
        .Add("job", job.id)
        .Add("cycles", job.cycles)
        .Add("error", job.error)
        .Emit();
    return;
  }
  LogLine line("job_finished");
  line.Add("job", job.id)
      .Add("state", StateWord(job.state))
      .Add("cycles", job.cycles)
      .Add("rms_pct", job.train_rms_pct)
      .Add("test_rms_pct", job.test_rms_pct)
      .Add("seconds", job.elapsed_seconds);
  if (!job.model_id.empty()) line.Add("model", job.model_id);
  if (!job.error.empty()) line.Add("reason", job.error);
  line.Emit();
}

void LogStoreError(absl::string_view job_id, const absl::Status& status) {
  LogLine("store_error")
      .Add("job", job_id)
      .Add("error", status.ToString())
      .Emit();
}

// ceil(a / b) for a >= 0, b > 0; no overflow even when a is near INT64_MAX.
int64_t CeilDiv(int64_t a, int64_t b) { return a / b + (a % b != 0); }

// Curve points a run of `options` reports: every report_every cycles and
// after the last.
int64_t CurvePoints(const TrainingOptions& options) {
  return CeilDiv(options.max_cycles, std::max(options.report_every, 1));
}

// Sets the record's figures (the best network's), stop reason and final
// state (STOPPED when stopped, else SUCCEEDED) from a finished run.
void RecordResult(const TrainingResult& result, JobRecord* record) {
  record->cycles = result.cycles;
  record->train_rms_pct = result.train_rms_pct;
  record->test_rms_pct = result.test_rms_pct;
  record->elapsed_seconds = result.elapsed_seconds;
  record->stop_reason = api::StopReasonToProto(result.stop_reason);
  record->state = result.stop_reason == StopReason::kStopRequested
                      ? v1::JOB_STATE_STOPPED
                      : v1::JOB_STATE_SUCCEEDED;
}

// Truncated to the store's resolution so page tokens compare exactly.
absl::Time NowMicros() {
  return absl::FromUnixMicros(absl::ToUnixMicros(absl::Now()));
}

}  // namespace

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
  if (options.max_stored_jobs < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "max_stored_jobs: must be >= 1, got ", options.max_stored_jobs));
  }
  if (options.max_curve_points_per_job < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_curve_points_per_job: must be >= 1, got ",
                     options.max_curve_points_per_job));
  }
  if (options.curve_flush_points < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "curve_flush_points: must be >= 1, got ", options.curve_flush_points));
  }
  if (store == nullptr || !train) {
    return absl::InvalidArgumentError(
        "JobManager: store and train are required");
  }
  ASSIGN_OR_RETURN(const int interrupted,
                   store->InterruptRunningJobs(
                       NowMicros(),
                       "the server stopped while the job ran; ResumeJob "
                       "continues it"));
  if (interrupted > 0) {
    LogLine("recovery").Add("interrupted_jobs", interrupted).Emit();
  }
  std::unique_ptr<JobManager> manager(
      new JobManager(options, store, pool, std::move(train)));
  RETURN_IF_ERROR(manager->RequeueStoredJobs());
  for (int i = 0; i < options.max_running_jobs; ++i) {
    manager->runners_.emplace_back([m = manager.get()] { m->RunnerLoop(); });
  }
  return manager;
}

JobManager::JobManager(const Options& options, JobStore* store,
                       ThreadPool* pool, TrainFunction train)
    : options_(options),
      curve_options_{options.curve_flush_points, options.curve_flush_interval,
                     options.max_curve_points_per_job,
                     options.curve_points_written},
      store_(store),
      pool_(pool),
      train_(std::move(train)) {}

JobManager::~JobManager() { Shutdown(absl::Now()); }

absl::StatusOr<std::shared_ptr<JobManager::ActiveJob>> JobManager::LoadJob(
    const JobRecord& record) {
  auto job = std::make_shared<ActiveJob>();
  v1::StartJobRequest request;
  if (!request.ParseFromString(record.request)) {
    return absl::DataLossError(
        absl::StrCat("store: job ", record.id, " has an unreadable request"));
  }
  ASSIGN_OR_RETURN(job->resolved, ResolveStartJobRequest(request));
  RETURN_IF_ERROR(CheckLimits(job->resolved.options));
  absl::StatusOr<CheckpointRecord> checkpoint =
      store_->GetCheckpoint(record.id);
  if (checkpoint.ok()) {
    job->resume_from = std::move(checkpoint->data);
    job->resume_cycle = checkpoint->cycle;
  } else if (!absl::IsNotFound(checkpoint.status())) {
    return checkpoint.status();
  }
  job->record = record;
  return job;
}

absl::Status JobManager::RequeueStoredJobs() {
  std::vector<JobRecord> queued;
  ListCursor cursor;
  while (true) {
    ASSIGN_OR_RETURN(std::vector<JobRecord> page,
                     store_->ListJobs(v1::JOB_STATE_QUEUED, cursor, 1000));
    if (page.empty()) break;
    cursor.create_time = page.back().create_time;
    cursor.id = page.back().id;
    for (JobRecord& record : page) queued.push_back(std::move(record));
  }
  // The listing is newest first; the queue runs oldest first.
  std::reverse(queued.begin(), queued.end());
  int requeued = 0;
  for (JobRecord& record : queued) {
    absl::StatusOr<std::shared_ptr<ActiveJob>> job = LoadJob(record);
    absl::MutexLock lock(&mu_);
    if (record.create_time > last_create_time_) {
      last_create_time_ = record.create_time;
    }
    if (job.ok()) {
      EnqueueLocked(*std::move(job));
      ++requeued;
      continue;
    }
    record.state = v1::JOB_STATE_FAILED;
    record.end_time = NowMicros();
    record.error =
        absl::StrCat("queued again after a restart: ", job.status().ToString());
    RETURN_IF_ERROR(store_->UpdateJob(record));
    LogFinished(record);
  }
  if (requeued > 0) LogLine("recovery").Add("queued_jobs", requeued).Emit();
  return absl::OkStatus();
}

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
  // Bounds the store's curve table: a client can't ask for a billion points.
  if (CurvePoints(options) > options_.max_curve_points_per_job) {
    const int64_t needed =
        CeilDiv(options.max_cycles, options_.max_curve_points_per_job);
    return absl::InvalidArgumentError(absl::StrCat(
        "options.report_every: max_cycles ", options.max_cycles,
        " / report_every ", options.report_every, " gives ",
        CurvePoints(options),
        " curve points, more than the server's "
        "max_curve_points_per_job (",
        options_.max_curve_points_per_job, "); use report_every >= ", needed,
        " or fewer max_cycles"));
  }
  return absl::OkStatus();
}

absl::StatusOr<JobRecord> JobManager::Submit(
    const v1::StartJobRequest& request) {
  // What is stored is echoed by every view of the job: bound it first,
  // naming the field when one string is the cause.
  RETURN_IF_ERROR(api::CheckTextFields(request, ""));
  const size_t request_bytes = request.ByteSizeLong();
  if (request_bytes > kMaxStartJobRequestBytes) {
    return absl::InvalidArgumentError(
        absl::StrCat("request: must be at most ", kMaxStartJobRequestBytes,
                     " bytes serialized, got ", request_bytes));
  }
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
    // Every job is created under mu_, so the count can't be overtaken.
    ASSIGN_OR_RETURN(const StoreStats stats, store_->Stats());
    if (stats.jobs >= options_.max_stored_jobs) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "the store holds ", stats.jobs,
          " jobs, the server's "
          "max_stored_jobs (",
          options_.max_stored_jobs, "); delete finished jobs to make room"));
    }
    JobRecord& record = job->record;
    record.id = ids_.Next("job");
    record.display_name = request.display_name();
    record.request = request.SerializeAsString();
    record.state = v1::JOB_STATE_QUEUED;
    record.create_time = NextCreateTime();
    RETURN_IF_ERROR(store_->CreateJob(record));
    queued = record;
    // Under mu_, so the queued line precedes the runner's started line.
    LogLine("job_queued")
        .Add("job", queued.id)
        .Add("name", queued.display_name)
        .Add("preset", job->resolved.preset)
        .Add("max_cycles", job->resolved.options.max_cycles)
        .Emit();
    EnqueueLocked(std::move(job));
  }
  return queued;
}

void JobManager::EnqueueLocked(std::shared_ptr<ActiveJob> job) {
  const std::string id = job->record.id;
  active_[id] = job;
  queue_.push_back(std::move(job));
  work_cv_.Signal();
  BumpLocked();
}

absl::StatusOr<JobRecord> JobManager::Resume(absl::string_view id) {
  std::shared_ptr<ActiveJob> job;
  JobRecord queued;
  {
    absl::MutexLock lock(&mu_);
    if (shutting_down_)
      return absl::UnavailableError("the server is shutting down");
    if (auto it = active_.find(id); it != active_.end()) {
      return absl::FailedPreconditionError(
          absl::StrCat("job ", id, " is ",
                       StateWord(it->second->running ? v1::JOB_STATE_RUNNING
                                                     : v1::JOB_STATE_QUEUED),
                       "; only an INTERRUPTED job can be resumed"));
    }
    ASSIGN_OR_RETURN(JobRecord record, store_->GetJob(id));
    if (record.state != v1::JOB_STATE_INTERRUPTED) {
      return absl::FailedPreconditionError(
          absl::StrCat("job ", id, " is ", StateWord(record.state),
                       "; only an INTERRUPTED job can be resumed"));
    }
    if (static_cast<int>(queue_.size()) >= options_.max_queued_jobs) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "job queue is full (", options_.max_queued_jobs, " jobs waiting)"));
    }
    ASSIGN_OR_RETURN(job, LoadJob(record));
    record.state = v1::JOB_STATE_QUEUED;
    record.end_time = absl::InfinitePast();
    record.error.clear();
    record.cycles = job->resume_cycle;
    record.stop_reason = v1::STOP_REASON_UNSPECIFIED;
    if (job->resume_from.empty()) {
      // Without a checkpoint the run starts over: so do its figures.
      record.train_rms_pct = 0.0;
      record.test_rms_pct = 0.0;
      record.elapsed_seconds = 0.0;
    }
    RETURN_IF_ERROR(store_->ResumeJob(record, job->resume_cycle));
    job->record = record;
    queued = record;
    LogLine("job_resumed")
        .Add("job", queued.id)
        .Add("from_cycle", job->resume_cycle)
        .Emit();
    EnqueueLocked(std::move(job));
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
      job->run_start = absl::Now();
      job->progress_cycle.store(job->resume_cycle);
      job->record.state = v1::JOB_STATE_RUNNING;
      job->record.start_time = NowMicros();
      absl::Status status = store_->UpdateJob(job->record);
      if (!status.ok()) LogStoreError(job->record.id, status);
      BumpLocked();
      started = job->record;
    }
    LogLine line("job_started");
    line.Add("job", started.id);
    if (!job->resume_from.empty()) line.Add("from_cycle", job->resume_cycle);
    line.Emit();
    Run(job, started);
  }
}

void JobManager::Run(const std::shared_ptr<ActiveJob>& job, JobRecord record) {
  // The first store error of the run fails the job after training.
  absl::Status store_status;
  auto note = [&](const absl::Status& status) {
    if (!status.ok() && store_status.ok()) store_status = status;
  };
  // Points kept so far: those before a resumed run's checkpoint.
  const int64_t kept_points = CeilDiv(
      job->resume_cycle, std::max(job->resolved.options.report_every, 1));
  CurveWriter curve(curve_options_, store_, &record, kept_points,
                    [this] { Bump(); });
  TrainingHooks hooks;
  hooks.stop = &job->stop;
  hooks.resume_from = job->resume_from;
  hooks.progress = [&](const CycleReport& point) {
    job->progress_cycle.store(point.cycle, std::memory_order_relaxed);
    note(curve.Add(point));
  };
  hooks.checkpoint = [&](int64_t cycle, const std::string& data) {
    // The curve up to `cycle` must be stored before the checkpoint that a
    // resume would continue after it.
    note(curve.Flush());
    const absl::Status saved = SaveCheckpoint(record.id, cycle, data);
    note(saved);
    if (saved.ok() && job->stop_after_checkpoint.load()) job->stop.store(true);
  };
  absl::StatusOr<TrainingResult> result = train_(job->resolved, pool_, hooks);
  note(curve.Flush());

  record.end_time = NowMicros();
  if (result.ok() && !store_status.ok()) result = store_status;
  if (!result.ok()) {
    record.state = v1::JOB_STATE_FAILED;
    record.error = result.status().ToString();
    Finish(job, std::move(record), nullptr);
    return;
  }
  bool interrupted = false;
  {
    absl::MutexLock lock(&mu_);
    interrupted = job->interrupted_by_shutdown &&
                  result->stop_reason == StopReason::kStopRequested;
  }
  if (interrupted) {
    // Resumable: no model, and the checkpoint (if any) stays.
    absl::StatusOr<CheckpointRecord> checkpoint =
        store_->GetCheckpoint(record.id);
    record.state = v1::JOB_STATE_INTERRUPTED;
    record.error = absl::StrCat(
        "the server shut down while the job ran; ResumeJob continues it "
        "from cycle ",
        checkpoint.ok() ? checkpoint->cycle : 0);
    Finish(job, std::move(record), nullptr);
    return;
  }
  absl::StatusOr<ModelRecord> model =
      BuildModelRecord(job->resolved, record, *result, ids_.Next("model"));
  if (!model.ok()) {
    record.state = v1::JOB_STATE_FAILED;
    record.error =
        absl::StrCat("publishing the model: ", model.status().ToString());
    Finish(job, std::move(record), nullptr);
    return;
  }
  RecordResult(*result, &record);
  if (record.state == v1::JOB_STATE_STOPPED)
    record.error = "stopped on request";
  record.model_id = model->id;
  Finish(job, std::move(record), &*model);
}

absl::Status JobManager::SaveCheckpoint(absl::string_view job_id, int64_t cycle,
                                        const std::string& data) {
  CheckpointRecord checkpoint;
  checkpoint.job_id = std::string(job_id);
  checkpoint.cycle = cycle;
  checkpoint.data = data;
  absl::Status status = store_->PutCheckpoint(checkpoint);
  if (!status.ok()) {
    LogStoreError(job_id, status);
    return status;
  }
  LogLine("job_checkpoint")
      .Add("job", job_id)
      .Add("cycle", cycle)
      .Add("bytes", static_cast<int64_t>(data.size()))
      .Emit();
  return absl::OkStatus();
}

void JobManager::Finish(const std::shared_ptr<ActiveJob>& job, JobRecord record,
                        const ModelRecord* model) {
  {
    // Under mu_, so no caller sees the final state in the store while the
    // job is still active here (DeleteJob right after it would fail).
    absl::MutexLock lock(&mu_);
    // An interrupted job keeps its checkpoint for ResumeJob.
    absl::Status status = record.state == v1::JOB_STATE_INTERRUPTED
                              ? store_->UpdateJob(record)
                              : store_->FinishJob(record, model);
    if (!status.ok()) {
      // The record must still leave RUNNING: retry without the model.
      record.state = v1::JOB_STATE_FAILED;
      record.error = absl::StrCat("store: ", status.ToString());
      record.model_id.clear();
      absl::Status retry = store_->UpdateJob(record);
      if (!retry.ok()) LogStoreError(record.id, retry);
    }
    job->record = record;
    active_.erase(record.id);
    BumpLocked();
  }
  LogFinished(record);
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
  LogFinished(stopped);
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
                     StateWord(it->second->running ? v1::JOB_STATE_RUNNING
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

JobManager::Activity JobManager::CurrentActivity() {
  const absl::Time now = absl::Now();
  Activity activity;
  absl::MutexLock lock(&mu_);
  activity.queued_jobs = static_cast<int>(queue_.size());
  for (const auto& [id, job] : active_) {
    if (!job->running) continue;
    ++activity.running_jobs;
    const double seconds = absl::ToDoubleSeconds(now - job->run_start);
    const int64_t cycles =
        job->progress_cycle.load(std::memory_order_relaxed) - job->resume_cycle;
    const double rate = seconds > 0 && cycles > 0 ? cycles / seconds : 0.0;
    activity.cycles_per_second += rate;
    activity.job_cycles_per_second.emplace_back(id, rate);
  }
  return activity;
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
  while (generation_ == seen && !joined_) {
    if (update_cv_.WaitWithDeadline(&mu_, deadline)) break;
  }
  return generation_;
}

bool JobManager::shutting_down() {
  absl::MutexLock lock(&mu_);
  return shutting_down_;
}

int JobManager::RunningLocked() const {
  int running = 0;
  for (const auto& [id, job] : active_) running += job->running ? 1 : 0;
  return running;
}

void JobManager::StopForShutdownLocked(ActiveJob& job, absl::Time now,
                                       absl::Duration budget) {
  if (job.stop.load()) return;  // Stop() was first: it ends STOPPED
  job.interrupted_by_shutdown = true;
  const int64_t every = job.resolved.options.checkpoint_every;
  const int64_t done = job.progress_cycle.load() - job.resume_cycle;
  const double seconds = absl::ToDoubleSeconds(now - job.run_start);
  if (every > 0 && done > 0 && seconds > 0) {
    const int64_t cycle = job.progress_cycle.load();
    const int64_t to_next = every - cycle % every;
    if (absl::Seconds(to_next * seconds / done) <= budget) {
      job.stop_after_checkpoint.store(true);
      LogLine("job_checkpoint_at_shutdown")
          .Add("job", job.record.id)
          .Add("cycle", cycle + to_next)
          .Emit();
      return;
    }
  }
  job.stop.store(true);
}

void JobManager::Shutdown(absl::Time deadline) {
  int left_queued = 0;
  {
    absl::MutexLock lock(&mu_);
    if (joined_) return;
    if (!shutting_down_) {
      shutting_down_ = true;
      const absl::Time now = absl::Now();
      for (auto& [id, job] : active_) {
        if (job->running)
          StopForShutdownLocked(*job, now, (deadline - now) / 2);
      }
      // Their records stay QUEUED: the next Create queues them again.
      for (const std::shared_ptr<ActiveJob>& job : queue_) {
        active_.erase(job->record.id);
      }
      left_queued = static_cast<int>(queue_.size());
      queue_.clear();
      work_cv_.SignalAll();
      BumpLocked();
    }
  }
  if (left_queued > 0) {
    LogLine("shutdown").Add("queued_jobs_kept", left_queued).Emit();
  }
  {
    // Jobs running on to a checkpoint get until the deadline.
    absl::MutexLock lock(&mu_);
    auto idle = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
      return RunningLocked() == 0;
    };
    while (!idle()) {
      if (update_cv_.WaitWithDeadline(&mu_, deadline)) break;
    }
    for (auto& [id, job] : active_) job->stop.store(true);
  }
  for (std::thread& runner : runners_) runner.join();
  absl::MutexLock lock(&mu_);
  joined_ = true;
  update_cv_.SignalAll();
}

}  // namespace roboemu::server

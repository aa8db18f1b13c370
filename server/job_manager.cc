#include "server/job_manager.h"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "api/names.h"
#include "api/text_fields.h"
#include "api/training_conversions.h"
#include "core/base/status_macros.h"
#include "server/curve_writer.h"
#include "server/job_log_lines.h"
#include "server/job_manager_options.h"
#include "server/log.h"
#include "server/model_record_builder.h"

namespace roboemu::server {
namespace {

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
  RETURN_IF_ERROR(CheckJobManagerOptions(options));
  if (store == nullptr || !train) {
    return absl::InvalidArgumentError(
        "JobManager: store and train are required");
  }
  std::unique_ptr<JobManager> manager(
      new JobManager(options, store, pool, std::move(train)));
  // Alone on the store: whatever runs was a previous process's.
  if (!options.shared_store)
    RETURN_IF_ERROR(manager->InterruptStoredRunningJobs());
  LogLine("replica")
      .Add("replica", manager->replica_id_)
      .Add("shared_store", options.shared_store ? "true" : "false")
      .Emit();
  manager->Beat();
  for (int i = 0; i < options.max_running_jobs; ++i) {
    manager->runners_.emplace_back([m = manager.get()] { m->RunnerLoop(); });
  }
  manager->heartbeat_ =
      std::thread([m = manager.get()] { m->HeartbeatLoop(); });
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
      train_(std::move(train)),
      replica_id_(options.replica_id.empty() ? ids_.Next("replica")
                                             : options.replica_id) {}

JobManager::~JobManager() { Shutdown(absl::Now()); }

absl::Status JobManager::InterruptStoredRunningJobs() {
  const absl::Time now = NowMicros();
  const std::string error =
      "the server stopped while the job ran; ResumeJob continues it";
  // Unclaimed ones (a server of before the queue) in one statement, then
  // the claimed ones, whose lease needs no waiting for.
  ASSIGN_OR_RETURN(int interrupted, store_->InterruptRunningJobs(now, error));
  ASSIGN_OR_RETURN(
      std::vector<JobRecord> running,
      store_->ListJobs(v1::JOB_STATE_RUNNING, ListCursor(), 1 << 30));
  for (JobRecord& record : running) {
    record.state = v1::JOB_STATE_INTERRUPTED;
    record.end_time = now;
    record.error = error;
    RETURN_IF_ERROR(store_->UpdateJob(record));
    ++interrupted;
  }
  if (interrupted > 0) {
    LogLine("recovery").Add("interrupted_jobs", interrupted).Emit();
  }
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
  return CheckJobLimits(options_, options);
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
    // Every job is created under mu_, so the count can't be overtaken here
    // (other replicas may overtake it by a few).
    ASSIGN_OR_RETURN(const StoreStats stats, store_->Stats());
    if (stats.queued_jobs >= options_.max_queued_jobs) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "job queue is full (", options_.max_queued_jobs, " jobs waiting)"));
    }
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
    WakeRunnerLocked();
  }
  return queued;
}

void JobManager::WakeRunnerLocked() {
  ++wakeups_;
  work_cv_.Signal();
  BumpLocked();
}

absl::StatusOr<std::shared_ptr<JobManager::ActiveJob>> JobManager::LoadJob(
    const JobRecord& record) const {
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

absl::StatusOr<JobRecord> JobManager::Resume(absl::string_view id) {
  JobRecord queued;
  {
    absl::MutexLock lock(&mu_);
    if (shutting_down_)
      return absl::UnavailableError("the server is shutting down");
    ASSIGN_OR_RETURN(JobRecord record, store_->GetJob(id));
    if (record.state != v1::JOB_STATE_INTERRUPTED) {
      return absl::FailedPreconditionError(
          absl::StrCat("job ", id, " is ", StateWord(record.state),
                       "; only an INTERRUPTED job can be resumed"));
    }
    ASSIGN_OR_RETURN(std::shared_ptr<ActiveJob> job, LoadJob(record));
    ASSIGN_OR_RETURN(const StoreStats stats, store_->Stats());
    if (stats.queued_jobs >= options_.max_queued_jobs) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "job queue is full (", options_.max_queued_jobs, " jobs waiting)"));
    }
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
    queued = record;
    LogLine("job_resumed")
        .Add("job", queued.id)
        .Add("from_cycle", job->resume_cycle)
        .Emit();
    WakeRunnerLocked();
  }
  return queued;
}

void JobManager::RunnerLoop() {
  while (true) {
    uint64_t wakeups = 0;
    {
      absl::MutexLock lock(&mu_);
      if (shutting_down_) return;
      wakeups = wakeups_;
    }
    if (ClaimAndRun()) continue;
    absl::MutexLock lock(&mu_);
    // A CondVar rather than Await: the condition then runs only on the
    // waiting thread, never inside another thread's Unlock.
    const absl::Time deadline = absl::Now() + options_.queue_poll;
    while (!shutting_down_ && wakeups_ == wakeups) {
      if (work_cv_.WaitWithDeadline(&mu_, deadline)) break;
    }
  }
}

bool JobManager::ClaimAndRun() {
  const absl::Time now = NowMicros();
  absl::StatusOr<std::optional<JobRecord>> claimed =
      store_->ClaimNextQueuedJob(replica_id_, now + options_.lease, now);
  if (!claimed.ok()) {
    LogStoreError("", claimed.status());
    return false;
  }
  if (!claimed->has_value()) return false;
  JobRecord& record = **claimed;
  absl::StatusOr<std::shared_ptr<ActiveJob>> loaded = LoadJob(record);
  if (!loaded.ok()) {
    auto job = std::make_shared<ActiveJob>();
    job->record = record;
    EndUnstarted(job, v1::JOB_STATE_FAILED, loaded.status().ToString());
    return true;
  }
  std::shared_ptr<ActiveJob> job = *std::move(loaded);
  bool shutting_down = false;
  {
    absl::MutexLock lock(&mu_);
    shutting_down = shutting_down_;
    job->run_start = absl::Now();
    job->progress_cycle.store(job->resume_cycle);
    active_[record.id] = job;
    BumpLocked();
  }
  if (shutting_down) {
    // Claimed as Shutdown began: back to the queue, as if never claimed.
    Release(record);
    absl::MutexLock lock(&mu_);
    active_.erase(record.id);
    BumpLocked();
    return true;
  }
  if (record.stop_requested) {
    EndUnstarted(job, v1::JOB_STATE_STOPPED, "stopped before it started");
    return true;
  }
  LogLine line("job_started");
  line.Add("job", record.id)
      .Add("attempt", record.attempt)
      .Add("replica", replica_id_);
  if (!job->resume_from.empty()) line.Add("from_cycle", job->resume_cycle);
  line.Emit();
  Run(job, record);
  return true;
}

void JobManager::EndUnstarted(const std::shared_ptr<ActiveJob>& job,
                              v1::JobState state, absl::string_view error) {
  JobRecord record = job->record;
  record.state = state;
  record.end_time = NowMicros();
  record.error = std::string(error);
  Finish(job, std::move(record), nullptr);
}

void JobManager::Release(const JobRecord& record) {
  // An expired lease is what RequeueExpiredLeases takes back.
  absl::Status status =
      store_->RenewLease(record.id, record.attempt, absl::InfinitePast())
          .status();
  if (status.ok()) status = store_->RequeueExpiredLeases(NowMicros()).status();
  if (!status.ok()) {
    LogStoreError(record.id, status);
    return;
  }
  LogLine("job_released")
      .Add("job", record.id)
      .Add("attempt", record.attempt)
      .Emit();
}

void JobManager::Run(const std::shared_ptr<ActiveJob>& job, JobRecord record) {
  // The first store error of the run fails the job after training.
  absl::Status store_status;
  auto note = [&](const absl::Status& status) {
    if (!status.ok() && store_status.ok()) store_status = status;
    if (absl::IsFailedPrecondition(status)) {
      // Fenced out: the job was requeued under another attempt.
      job->lost.store(true);
      job->stop.store(true);
    }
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
    const absl::Status saved =
        SaveCheckpoint(record.id, record.attempt, cycle, data);
    note(saved);
    if (saved.ok() && job->stop_after_checkpoint.load()) job->stop.store(true);
  };
  absl::StatusOr<TrainingResult> result = train_(job->resolved, pool_, hooks);
  if (!job->lost.load()) note(curve.Flush());
  bool interrupted = false;
  {
    absl::MutexLock lock(&mu_);
    interrupted = job->interrupted_by_shutdown && result.ok() &&
                  result->stop_reason == StopReason::kStopRequested;
  }
  const bool released = interrupted && options_.shared_store;
  if (job->lost.load() || released) {
    // Another replica has (or will have) the job: leave it to that one.
    if (released) Release(record);
    LogLine(released ? "job_handed_back" : "job_lease_lost")
        .Add("job", record.id)
        .Add("attempt", record.attempt)
        .Emit();
    absl::MutexLock lock(&mu_);
    active_.erase(record.id);
    BumpLocked();
    return;
  }

  record.end_time = NowMicros();
  if (result.ok() && !store_status.ok()) result = store_status;
  if (interrupted && result.ok()) {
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
  if (!result.ok()) {
    record.state = v1::JOB_STATE_FAILED;
    record.error = result.status().ToString();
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

absl::Status JobManager::SaveCheckpoint(absl::string_view job_id,
                                        int64_t attempt, int64_t cycle,
                                        const std::string& data) {
  CheckpointRecord checkpoint;
  checkpoint.job_id = std::string(job_id);
  checkpoint.cycle = cycle;
  checkpoint.data = data;
  absl::Status status = store_->PutCheckpoint(checkpoint, attempt);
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
    // An interrupted job keeps its checkpoint for Resume.
    absl::Status status =
        record.state == v1::JOB_STATE_INTERRUPTED
            ? store_->UpdateJob(record, record.attempt)
            : store_->FinishJob(record, model, record.attempt);
    if (absl::IsFailedPrecondition(status) || absl::IsNotFound(status)) {
      // The claim is gone: the job is another replica's now (or deleted).
      LogStoreError(record.id, status);
      active_.erase(record.id);
      BumpLocked();
      return;
    }
    if (!status.ok()) {
      // The record must still leave RUNNING: retry without the model.
      record.state = v1::JOB_STATE_FAILED;
      record.error = absl::StrCat("store: ", status.ToString());
      record.model_id.clear();
      absl::Status retry = store_->FinishJob(record, nullptr, record.attempt);
      if (!retry.ok()) LogStoreError(record.id, retry);
    }
    job->record = record;
    active_.erase(record.id);
    BumpLocked();
  }
  LogFinished(record);
}

absl::StatusOr<JobRecord> JobManager::Stop(absl::string_view id) {
  JobRecord record;
  {
    absl::MutexLock lock(&mu_);
    if (auto it = active_.find(id); it != active_.end()) {
      it->second->stop.store(true);
      return store_->GetJob(id);
    }
    ASSIGN_OR_RETURN(record, store_->GetJob(id));
    if (record.state != v1::JOB_STATE_QUEUED &&
        record.state != v1::JOB_STATE_RUNNING) {
      return record;
    }
    // Seen by the replica running it at its next heartbeat, or by the one
    // that claims it next.
    absl::Status requested = store_->RequestStop(id);
    if (absl::IsFailedPrecondition(requested)) return store_->GetJob(id);
    RETURN_IF_ERROR(requested);
    if (record.state == v1::JOB_STATE_RUNNING) return store_->GetJob(id);
    // Still queued: stopped now. Should a replica claim it meanwhile, this
    // write ends its claim (its writes are fenced by state RUNNING).
    record.state = v1::JOB_STATE_STOPPED;
    record.end_time = NowMicros();
    record.error = "stopped before it started";
    RETURN_IF_ERROR(store_->UpdateJob(record));
    BumpLocked();
  }
  LogFinished(record);
  return record;
}

absl::StatusOr<JobRecord> JobManager::Get(absl::string_view id) {
  return store_->GetJob(id);
}

absl::Status JobManager::Delete(absl::string_view id) {
  absl::MutexLock lock(&mu_);
  ASSIGN_OR_RETURN(const JobRecord record, store_->GetJob(id));
  if (active_.contains(id) || record.state == v1::JOB_STATE_QUEUED ||
      record.state == v1::JOB_STATE_RUNNING) {
    return absl::FailedPreconditionError(absl::StrCat(
        "job ", id, " is ",
        StateWord(active_.contains(id) ? v1::JOB_STATE_RUNNING : record.state),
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
  absl::StatusOr<StoreStats> stats = store_->Stats();
  if (stats.ok()) activity.queued_jobs = static_cast<int>(stats->queued_jobs);
  absl::MutexLock lock(&mu_);
  for (const auto& [id, job] : active_) {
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

std::unique_ptr<JobStore::Subscription> JobManager::FollowOtherReplicas(
    absl::string_view job_id) {
  return store_->Subscribe(job_id, [this] { Bump(); });
}

void JobManager::HeartbeatLoop() {
  while (true) {
    {
      absl::MutexLock lock(&mu_);
      const absl::Time deadline = absl::Now() + options_.heartbeat;
      while (!shutting_down_) {
        if (shutdown_cv_.WaitWithDeadline(&mu_, deadline)) break;
      }
      if (shutting_down_) return;
    }
    Beat();
  }
}

void JobManager::Beat() {
  std::vector<std::shared_ptr<ActiveJob>> running;
  {
    absl::MutexLock lock(&mu_);
    for (const auto& [id, job] : active_) running.push_back(job);
  }
  const absl::Time now = NowMicros();
  for (const std::shared_ptr<ActiveJob>& job : running) {
    absl::StatusOr<bool> renewed = store_->RenewLease(
        job->record.id, job->record.attempt, now + options_.lease);
    if (renewed.ok()) {
      if (*renewed) job->stop.store(true);  // StopJob on some replica
    } else if (absl::IsFailedPrecondition(renewed.status()) ||
               absl::IsNotFound(renewed.status())) {
      job->lost.store(true);
      job->stop.store(true);
    } else {
      LogStoreError(job->record.id, renewed.status());
    }
  }
  absl::Status alive =
      store_->Heartbeat(replica_id_, now, now - 10 * options_.lease);
  if (!alive.ok() && !absl::IsUnimplemented(alive)) {
    LogStoreError("", alive);
  }
  absl::StatusOr<int> requeued = store_->RequeueExpiredLeases(now);
  if (!requeued.ok()) {
    LogStoreError("", requeued.status());
  } else if (*requeued > 0) {
    LogLine("requeued_expired_leases").Add("jobs", *requeued).Emit();
    absl::MutexLock lock(&mu_);
    ++wakeups_;
    work_cv_.SignalAll();
    BumpLocked();
  }
}

bool JobManager::shutting_down() {
  absl::MutexLock lock(&mu_);
  return shutting_down_;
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
  {
    absl::MutexLock lock(&mu_);
    if (joined_) return;
    if (!shutting_down_) {
      shutting_down_ = true;
      const absl::Time now = absl::Now();
      for (auto& [id, job] : active_) {
        StopForShutdownLocked(*job, now, (deadline - now) / 2);
      }
      work_cv_.SignalAll();
      shutdown_cv_.SignalAll();
      BumpLocked();
    }
  }
  {
    // Jobs running on to a checkpoint get until the deadline; queued jobs
    // stay QUEUED in the store.
    absl::MutexLock lock(&mu_);
    while (!active_.empty()) {
      if (update_cv_.WaitWithDeadline(&mu_, deadline)) break;
    }
    for (auto& [id, job] : active_) job->stop.store(true);
  }
  for (std::thread& runner : runners_) runner.join();
  if (heartbeat_.joinable()) heartbeat_.join();
  absl::MutexLock lock(&mu_);
  joined_ = true;
  update_cv_.SignalAll();
}

}  // namespace roboemu::server

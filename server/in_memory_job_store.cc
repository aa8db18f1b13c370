#include "server/in_memory_job_store.h"

#include <algorithm>
#include <iterator>
#include <limits>
#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "core/base/status_macros.h"

namespace roboemu::server {
namespace {

// Replaces `stored` by `job` but keeps the queue state.
void ReplaceKeepingQueueState(const JobRecord& job, JobRecord* stored) {
  JobRecord updated = job;
  updated.attempt = stored->attempt;
  updated.replica_id = std::move(stored->replica_id);
  updated.lease_deadline = stored->lease_deadline;
  updated.stop_requested = stored->stop_requested;
  *stored = std::move(updated);
}

// Sorts jobs or models newest first (ties by id, descending), the order
// of every listing, and keeps the first `limit`.
template <typename Record>
std::vector<Record> NewestFirst(std::vector<Record> records, int limit) {
  std::sort(
      records.begin(), records.end(), [](const Record& a, const Record& b) {
        return std::tie(a.create_time, a.id) > std::tie(b.create_time, b.id);
      });
  if (static_cast<int>(records.size()) > limit) records.resize(limit);
  return records;
}

}  // namespace

absl::StatusOr<JobRecord*> InMemoryJobStore::FencedJob(absl::string_view id,
                                                       int64_t attempt) {
  auto it = jobs_.find(id);
  JobRecord* job = it == jobs_.end() ? nullptr : &it->second;
  RETURN_IF_ERROR(CheckAttempt(id, attempt, job));
  return job;
}

void InMemoryJobStore::TrimCurve(absl::string_view id, int64_t after_cycle) {
  auto curve = curves_.find(id);
  if (curve == curves_.end()) return;
  std::vector<CycleReport>& points = curve->second;
  points.erase(std::remove_if(points.begin(), points.end(),
                              [after_cycle](const CycleReport& p) {
                                return p.cycle > after_cycle;
                              }),
               points.end());
}

void InMemoryJobStore::AddEvent(absl::string_view job_id, JobEvent event) {
  events_[std::string(job_id)].push_back(std::move(event));
}

absl::StatusOr<std::vector<JobEvent>> InMemoryJobStore::ListJobEvents(
    absl::string_view job_id) {
  absl::MutexLock lock(&mu_);
  if (jobs_.find(job_id) == jobs_.end()) {
    return absl::NotFoundError(absl::StrCat("job ", job_id));
  }
  auto it = events_.find(job_id);
  if (it == events_.end()) return std::vector<JobEvent>();
  return it->second;
}

absl::Status InMemoryJobStore::Heartbeat(absl::string_view replica_id,
                                         absl::Time now,
                                         absl::Time forget_before) {
  RETURN_IF_ERROR(CheckReplicaId(replica_id));
  absl::MutexLock lock(&mu_);
  replicas_[std::string(replica_id)] = now;
  for (auto it = replicas_.begin(); it != replicas_.end();) {
    it = it->second < forget_before ? replicas_.erase(it) : std::next(it);
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<ReplicaRecord>> InMemoryJobStore::ListReplicas() {
  absl::MutexLock lock(&mu_);
  std::vector<ReplicaRecord> replicas;
  for (const auto& [id, time] : replicas_) replicas.push_back({id, time});
  return replicas;
}

absl::Status InMemoryJobStore::CreateJob(const JobRecord& job) {
  absl::MutexLock lock(&mu_);
  if (!jobs_.emplace(job.id, job).second) {
    return absl::AlreadyExistsError(absl::StrCat("job ", job.id, " exists"));
  }
  return absl::OkStatus();
}

absl::Status InMemoryJobStore::UpdateJob(const JobRecord& job,
                                         int64_t attempt) {
  absl::MutexLock lock(&mu_);
  ASSIGN_OR_RETURN(JobRecord * stored, FencedJob(job.id, attempt));
  ReplaceKeepingQueueState(job, stored);
  return absl::OkStatus();
}

absl::Status InMemoryJobStore::FinishJob(const JobRecord& job,
                                         const ModelRecord* model,
                                         int64_t attempt) {
  absl::MutexLock lock(&mu_);
  ASSIGN_OR_RETURN(JobRecord * stored, FencedJob(job.id, attempt));
  if (model != nullptr && models_.count(model->id) > 0) {
    return absl::AlreadyExistsError(
        absl::StrCat("model ", model->id, " exists"));
  }
  ReplaceKeepingQueueState(job, stored);
  if (attempt != kNoAttempt) {
    AddEvent(job.id, {absl::Now(), attempt, "", kJobFinished,
                      v1::JobState_Name(job.state)});
  }
  if (auto checkpoint = checkpoints_.find(job.id);
      checkpoint != checkpoints_.end()) {
    checkpoints_.erase(checkpoint);
  }
  if (model != nullptr) models_.emplace(model->id, *model);
  return absl::OkStatus();
}

absl::StatusOr<JobRecord> InMemoryJobStore::GetJob(absl::string_view id) {
  absl::MutexLock lock(&mu_);
  auto it = jobs_.find(id);
  if (it == jobs_.end()) return absl::NotFoundError(absl::StrCat("job ", id));
  return it->second;
}

absl::StatusOr<std::vector<JobRecord>> InMemoryJobStore::ListJobs(
    std::optional<v1::JobState> state, const ListCursor& after, int limit) {
  absl::MutexLock lock(&mu_);
  std::vector<JobRecord> out;
  for (const auto& [id, job] : jobs_) {
    if (state.has_value() && job.state != *state) continue;
    if (!AfterCursor(job.create_time, job.id, after)) continue;
    out.push_back(job);
  }
  return NewestFirst(std::move(out), limit);
}

absl::Status InMemoryJobStore::DeleteJob(absl::string_view id) {
  absl::MutexLock lock(&mu_);
  auto it = jobs_.find(id);
  if (it == jobs_.end()) return absl::NotFoundError(absl::StrCat("job ", id));
  jobs_.erase(it);
  auto curve = curves_.find(id);
  if (curve != curves_.end()) curves_.erase(curve);
  auto checkpoint = checkpoints_.find(id);
  if (checkpoint != checkpoints_.end()) checkpoints_.erase(checkpoint);
  auto events = events_.find(id);
  if (events != events_.end()) events_.erase(events);
  return absl::OkStatus();
}

absl::StatusOr<int> InMemoryJobStore::InterruptRunningJobs(
    absl::Time now, absl::string_view error) {
  absl::MutexLock lock(&mu_);
  int count = 0;
  for (auto& [id, job] : jobs_) {
    if (job.state == v1::JOB_STATE_RUNNING && job.replica_id.empty()) {
      job.state = v1::JOB_STATE_INTERRUPTED;
      job.end_time = now;
      job.error = std::string(error);
      ++count;
    }
  }
  return count;
}

absl::Status InMemoryJobStore::AppendCurve(absl::string_view job_id,
                                           absl::Span<const CycleReport> points,
                                           int64_t attempt) {
  absl::MutexLock lock(&mu_);
  RETURN_IF_ERROR(FencedJob(job_id, attempt).status());
  auto& curve = curves_[std::string(job_id)];
  curve.insert(curve.end(), points.begin(), points.end());
  return absl::OkStatus();
}

absl::StatusOr<std::vector<CycleReport>> InMemoryJobStore::ReadCurve(
    absl::string_view job_id, int64_t from_cycle, int limit) {
  absl::MutexLock lock(&mu_);
  if (jobs_.find(job_id) == jobs_.end()) {
    return absl::NotFoundError(absl::StrCat("job ", job_id));
  }
  std::vector<CycleReport> out;
  auto it = curves_.find(job_id);
  if (it == curves_.end()) return out;
  for (const CycleReport& point : it->second) {
    if (point.cycle < from_cycle) continue;
    if (static_cast<int>(out.size()) >= limit) break;
    out.push_back(point);
  }
  return out;
}

absl::Status InMemoryJobStore::PutCheckpoint(const CheckpointRecord& checkpoint,
                                             int64_t attempt) {
  absl::MutexLock lock(&mu_);
  RETURN_IF_ERROR(FencedJob(checkpoint.job_id, attempt).status());
  checkpoints_[checkpoint.job_id] = checkpoint;
  return absl::OkStatus();
}

absl::StatusOr<CheckpointRecord> InMemoryJobStore::GetCheckpoint(
    absl::string_view job_id) {
  absl::MutexLock lock(&mu_);
  auto it = checkpoints_.find(job_id);
  if (it == checkpoints_.end()) {
    return absl::NotFoundError(absl::StrCat("checkpoint of job ", job_id));
  }
  return it->second;
}

absl::Status InMemoryJobStore::ResumeJob(const JobRecord& job,
                                         int64_t after_cycle) {
  absl::MutexLock lock(&mu_);
  ASSIGN_OR_RETURN(JobRecord * stored, FencedJob(job.id, kNoAttempt));
  const int64_t attempt = stored->attempt;
  *stored = job;
  stored->attempt = attempt;
  stored->replica_id.clear();
  stored->lease_deadline = absl::InfinitePast();
  stored->stop_requested = false;
  TrimCurve(job.id, after_cycle);
  return absl::OkStatus();
}

absl::StatusOr<std::optional<JobRecord>> InMemoryJobStore::ClaimNextQueuedJob(
    absl::string_view replica_id, absl::Time lease_deadline, absl::Time now) {
  RETURN_IF_ERROR(CheckReplicaId(replica_id));
  absl::MutexLock lock(&mu_);
  JobRecord* oldest = nullptr;
  for (auto& [id, job] : jobs_) {
    if (job.state != v1::JOB_STATE_QUEUED) continue;
    if (oldest == nullptr || std::tie(job.create_time, job.id) <
                                 std::tie(oldest->create_time, oldest->id)) {
      oldest = &job;
    }
  }
  if (oldest == nullptr) return std::nullopt;
  oldest->state = v1::JOB_STATE_RUNNING;
  ++oldest->attempt;
  oldest->replica_id = std::string(replica_id);
  oldest->lease_deadline = lease_deadline;
  oldest->start_time = now;
  AddEvent(oldest->id,
           {now, oldest->attempt, std::string(replica_id), kJobClaimed, ""});
  return *oldest;
}

absl::StatusOr<bool> InMemoryJobStore::RenewLease(absl::string_view job_id,
                                                  int64_t attempt,
                                                  absl::Time lease_deadline) {
  RETURN_IF_ERROR(CheckClaimedAttempt(attempt));
  absl::MutexLock lock(&mu_);
  ASSIGN_OR_RETURN(JobRecord * job, FencedJob(job_id, attempt));
  job->lease_deadline = lease_deadline;
  return job->stop_requested;
}

absl::StatusOr<int> InMemoryJobStore::RequeueExpiredLeases(absl::Time now) {
  absl::MutexLock lock(&mu_);
  int count = 0;
  for (auto& [id, job] : jobs_) {
    if (job.state != v1::JOB_STATE_RUNNING || job.replica_id.empty() ||
        job.lease_deadline >= now) {
      continue;
    }
    auto checkpoint = checkpoints_.find(id);
    const bool resumable = checkpoint != checkpoints_.end();
    job.state = v1::JOB_STATE_QUEUED;
    job.replica_id.clear();
    job.lease_deadline = absl::InfinitePast();
    job.cycles = resumable ? checkpoint->second.cycle : 0;
    TrimCurve(id, resumable ? checkpoint->second.cycle
                            : std::numeric_limits<int64_t>::min());
    AddEvent(id, {now, job.attempt, "", kJobRequeued,
                  RequeueDetail(resumable ? std::optional<int64_t>(
                                                checkpoint->second.cycle)
                                          : std::nullopt)});
    ++count;
  }
  return count;
}

absl::Status InMemoryJobStore::RequestStop(absl::string_view job_id) {
  absl::MutexLock lock(&mu_);
  ASSIGN_OR_RETURN(JobRecord * job, FencedJob(job_id, kNoAttempt));
  if (job->state != v1::JOB_STATE_QUEUED &&
      job->state != v1::JOB_STATE_RUNNING) {
    return NotStoppableError(job_id, job->state);
  }
  job->stop_requested = true;
  return absl::OkStatus();
}

absl::StatusOr<StoreStats> InMemoryJobStore::Stats() {
  absl::MutexLock lock(&mu_);
  StoreStats stats;
  stats.jobs = static_cast<int64_t>(jobs_.size());
  stats.models = static_cast<int64_t>(models_.size());
  for (const auto& [id, job] : jobs_) {
    stats.queued_jobs += job.state == v1::JOB_STATE_QUEUED;
    stats.running_jobs += job.state == v1::JOB_STATE_RUNNING;
    stats.bytes += job.id.size() + job.display_name.size() +
                   job.request.size() + job.error.size() + sizeof(JobRecord);
  }
  for (const auto& [id, curve] : curves_) {
    stats.bytes += curve.size() * sizeof(CycleReport);
  }
  for (const auto& [id, model] : models_) {
    stats.bytes +=
        model.metadata.size() + model.emulator.size() + sizeof(ModelRecord);
  }
  for (const auto& [id, checkpoint] : checkpoints_) {
    stats.bytes += checkpoint.data.size() + sizeof(CheckpointRecord);
  }
  return stats;
}

absl::Status InMemoryJobStore::PutModel(const ModelRecord& model) {
  absl::MutexLock lock(&mu_);
  if (!models_.emplace(model.id, model).second) {
    return absl::AlreadyExistsError(
        absl::StrCat("model ", model.id, " exists"));
  }
  return absl::OkStatus();
}

absl::StatusOr<ModelRecord> InMemoryJobStore::GetModel(absl::string_view id) {
  absl::MutexLock lock(&mu_);
  auto it = models_.find(id);
  if (it == models_.end())
    return absl::NotFoundError(absl::StrCat("model ", id));
  return it->second;
}

absl::StatusOr<std::vector<ModelRecord>> InMemoryJobStore::ListModels(
    const ListCursor& after, int limit) {
  absl::MutexLock lock(&mu_);
  std::vector<ModelRecord> out;
  for (const auto& [id, model] : models_) {
    if (AfterCursor(model.create_time, model.id, after)) out.push_back(model);
  }
  return NewestFirst(std::move(out), limit);
}

absl::Status InMemoryJobStore::DeleteModel(absl::string_view id) {
  absl::MutexLock lock(&mu_);
  auto it = models_.find(id);
  if (it == models_.end())
    return absl::NotFoundError(absl::StrCat("model ", id));
  models_.erase(it);
  return absl::OkStatus();
}

}  // namespace roboemu::server

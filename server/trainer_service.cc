#include "server/trainer_service.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "api/grpc_status.h"
#include "api/job_states.h"
#include "api/text_fields.h"
#include "api/training_conversions.h"
#include "core/base/status_macros.h"
#include "server/curve_follower.h"
#include "server/page_tokens.h"
#include "server/record_views.h"

namespace roboemu::server {
namespace {

// GetJob, StopJob and ResumeJob: checks the job id, applies `action`
// (JobManager::Get, Stop or Resume) to it and answers the job it returns.
absl::Status ActOnJob(
    JobManager* manager,
    absl::StatusOr<JobRecord> (JobManager::*action)(absl::string_view),
    absl::string_view id, v1::Job* response) {
  RETURN_IF_ERROR(api::CheckId(id, "job_id"));
  ASSIGN_OR_RETURN(JobRecord record, (manager->*action)(id));
  ASSIGN_OR_RETURN(*response, JobToProto(record));
  return absl::OkStatus();
}

}  // namespace

grpc::Status TrainerServiceImpl::StartJob(grpc::ServerContext*,
                                          const v1::StartJobRequest* request,
                                          v1::StartJobResponse* response) {
  absl::Status status = [&]() -> absl::Status {
    if (models_) RETURN_IF_ERROR(CheckControllerModels(*request, models_));
    ASSIGN_OR_RETURN(JobRecord record, manager_->Submit(*request));
    response->set_job_id(record.id);
    ASSIGN_OR_RETURN(*response->mutable_job(), JobToProto(record));
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

grpc::Status TrainerServiceImpl::StopJob(grpc::ServerContext*,
                                         const v1::StopJobRequest* request,
                                         v1::Job* response) {
  return api::ToGrpcStatus(
      ActOnJob(manager_, &JobManager::Stop, request->job_id(), response));
}

grpc::Status TrainerServiceImpl::GetJob(grpc::ServerContext*,
                                        const v1::GetJobRequest* request,
                                        v1::Job* response) {
  return api::ToGrpcStatus(
      ActOnJob(manager_, &JobManager::Get, request->job_id(), response));
}

grpc::Status TrainerServiceImpl::ListJobs(grpc::ServerContext*,
                                          const v1::ListJobsRequest* request,
                                          v1::ListJobsResponse* response) {
  absl::Status status = [&]() -> absl::Status {
    std::optional<v1::JobState> state;
    if (request->state() != v1::JOB_STATE_UNSPECIFIED) {
      if (!v1::JobState_IsValid(request->state())) {
        return absl::InvalidArgumentError(absl::StrCat(
            "state: unknown value ", static_cast<int>(request->state())));
      }
      state = request->state();
    }
    ASSIGN_OR_RETURN(const int limit,
                     PageSize(request->page_size(), "page_size"));
    ASSIGN_OR_RETURN(ListCursor cursor,
                     CursorFromPageToken(request->page_token(), "page_token"));
    // One extra row tells whether another page follows.
    ASSIGN_OR_RETURN(std::vector<JobRecord> records,
                     manager_->List(state, cursor, limit + 1));
    std::vector<v1::Job> jobs;
    for (const JobRecord& record : records) {
      ASSIGN_OR_RETURN(jobs.emplace_back(), JobToProto(record));
    }
    response->set_next_page_token(
        FillPage(std::move(jobs), limit, response->mutable_jobs()));
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

grpc::Status TrainerServiceImpl::DeleteJob(grpc::ServerContext*,
                                           const v1::DeleteJobRequest* request,
                                           v1::DeleteJobResponse*) {
  absl::Status status = api::CheckId(request->job_id(), "job_id");
  if (status.ok()) status = manager_->Delete(request->job_id());
  return api::ToGrpcStatus(status);
}

grpc::Status TrainerServiceImpl::ResumeJob(grpc::ServerContext*,
                                           const v1::ResumeJobRequest* request,
                                           v1::Job* response) {
  return api::ToGrpcStatus(
      ActOnJob(manager_, &JobManager::Resume, request->job_id(), response));
}

grpc::Status TrainerServiceImpl::ServerStatus(
    grpc::ServerContext*, const v1::ServerStatusRequest*,
    v1::ServerStatusResponse* response) {
  absl::Status status =
      status_ == nullptr
          ? absl::UnimplementedError("ServerStatus: not configured")
          : status_->Fill(response);
  return api::ToGrpcStatus(status);
}

grpc::Status TrainerServiceImpl::WatchJob(
    grpc::ServerContext* context, const v1::WatchJobRequest* request,
    grpc::ServerWriter<v1::WatchJobResponse>* writer) {
  absl::Status status = [&]() -> absl::Status {
    RETURN_IF_ERROR(api::CheckId(request->job_id(), "job_id"));
    if (request->from_cycle() < 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          "from_cycle: must be >= 0, got ", request->from_cycle()));
    }
    RETURN_IF_ERROR(manager_->Get(request->job_id()).status());
    CurveFollower follower(manager_, request->job_id(), request->from_cycle(),
                           options_.watch_batch, options_.watch_poll);
    while (true) {
      if (context->IsCancelled())
        return absl::CancelledError("watch cancelled");
      ASSIGN_OR_RETURN(CurveFollower::Batch batch, follower.Next());
      for (const CycleReport& point : batch.points) {
        v1::WatchJobResponse message;
        api::CurvePointToProto(point, message.mutable_point());
        if (!writer->Write(message)) {
          return absl::CancelledError("watcher went away");
        }
      }
      if (batch.final_job) {
        v1::WatchJobResponse message;
        ASSIGN_OR_RETURN(*message.mutable_final_job(),
                         JobToProto(*batch.final_job));
        writer->Write(message);
        return absl::OkStatus();
      }
      if (batch.points.empty() && manager_->shutting_down()) {
        ASSIGN_OR_RETURN(JobRecord record, manager_->Get(request->job_id()));
        if (record.state == v1::JOB_STATE_QUEUED) {
          // It stays queued for the next server process.
          return absl::UnavailableError(
              absl::StrCat("the server is shutting down; job ", record.id,
                           " stays QUEUED and runs after the restart"));
        }
      }
    }
  }();
  return api::ToGrpcStatus(status);
}

}  // namespace roboemu::server

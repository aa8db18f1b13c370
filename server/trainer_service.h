// The Trainer gRPC service: a stateless adapter over JobManager.
#ifndef ROBOEMU_SERVER_TRAINER_SERVICE_H_
#define ROBOEMU_SERVER_TRAINER_SERVICE_H_

#include "absl/time/time.h"
#include "roboemu/v1/trainer.grpc.pb.h"
#include "server/job_manager.h"
#include "server/server_status.h"

namespace roboemu::server {

// Validates, calls the manager, converts the status (RpcLogInterceptor
// logs the failures). Never trains inline.
// Thread-safe.
class TrainerServiceImpl final : public v1::Trainer::Service {
 public:
  struct Options {
    // How long WatchJob sleeps between checks for news and cancellation.
    absl::Duration watch_poll = absl::Milliseconds(200);
    // Curve points read from the store per batch.
    int watch_batch = 256;
  };

  // `manager` and `status` are not owned; without `status` ServerStatus is
  // UNIMPLEMENTED. StartJob checks a controller job's models against
  // `models` (without it, the run fails on a bad model instead).
  TrainerServiceImpl(const Options& options, JobManager* manager,
                     ServerStatusReporter* status = nullptr,
                     EmulatorLookup models = nullptr)
      : options_(options),
        manager_(manager),
        status_(status),
        models_(std::move(models)) {}

  grpc::Status StartJob(grpc::ServerContext* context,
                        const v1::StartJobRequest* request,
                        v1::StartJobResponse* response) override;
  grpc::Status StopJob(grpc::ServerContext* context,
                       const v1::StopJobRequest* request,
                       v1::Job* response) override;
  grpc::Status GetJob(grpc::ServerContext* context,
                      const v1::GetJobRequest* request,
                      v1::Job* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context,
                        const v1::ListJobsRequest* request,
                        v1::ListJobsResponse* response) override;
  grpc::Status DeleteJob(grpc::ServerContext* context,
                         const v1::DeleteJobRequest* request,
                         v1::DeleteJobResponse* response) override;
  grpc::Status WatchJob(
      grpc::ServerContext* context, const v1::WatchJobRequest* request,
      grpc::ServerWriter<v1::WatchJobResponse>* writer) override;
  grpc::Status ResumeJob(grpc::ServerContext* context,
                         const v1::ResumeJobRequest* request,
                         v1::Job* response) override;
  grpc::Status ServerStatus(grpc::ServerContext* context,
                            const v1::ServerStatusRequest* request,
                            v1::ServerStatusResponse* response) override;

 private:
  const Options options_;
  JobManager* const manager_;           // Not owned.
  ServerStatusReporter* const status_;  // Not owned; may be null.
  const EmulatorLookup models_;         // May be empty.
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_TRAINER_SERVICE_H_

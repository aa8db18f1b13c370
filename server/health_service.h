// The standard health protocol (grpc.health.v1.Health) of the server as a
// whole ("") and of each of its services by full name
// ("roboemu.v1.Trainer", ...). Unlike gRPC's default health service, it
// ends its Watch streams when the server shuts down, right after telling
// the watchers NOT_SERVING, so an open watch never holds the server for
// its grace period.
#ifndef ROBOEMU_SERVER_HEALTH_SERVICE_H_
#define ROBOEMU_SERVER_HEALTH_SERVICE_H_

#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace roboemu::server {

// Thread-safe.
class HealthServiceImpl final : public grpc::health::v1::Health::Service {
 public:
  // Every service of `services` and "" start SERVING. Watch wakes at least
  // every `poll` to notice a cancelled call.
  explicit HealthServiceImpl(const std::vector<std::string>& services,
                             absl::Duration poll = absl::Milliseconds(100));

  // The status of request.service; NOT_FOUND for a name it doesn't know.
  grpc::Status Check(grpc::ServerContext* context,
                     const grpc::health::v1::HealthCheckRequest* request,
                     grpc::health::v1::HealthCheckResponse* response) override;
  // Sends the status of request.service (SERVICE_UNKNOWN for a name it
  // doesn't know) and then every change, until the client cancels or
  // Shutdown(); ends with OK either way.
  grpc::Status Watch(grpc::ServerContext* context,
                     const grpc::health::v1::HealthCheckRequest* request,
                     grpc::ServerWriter<grpc::health::v1::HealthCheckResponse>*
                         writer) override ABSL_LOCKS_EXCLUDED(mu_);

  // Sets every status NOT_SERVING for good; watchers receive it and their
  // streams end. Idempotent.
  void Shutdown() ABSL_LOCKS_EXCLUDED(mu_);

 private:
  using ServingStatus = grpc::health::v1::HealthCheckResponse::ServingStatus;

  // The status of `service`, SERVICE_UNKNOWN if it is not one of ours.
  ServingStatus StatusLocked(const std::string& service) const
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  // Constant after construction.
  const std::vector<std::string> services_;  // "" first
  const absl::Duration poll_;

  absl::Mutex mu_;
  absl::CondVar changed_;  // shut_down_ was set
  bool shut_down_ ABSL_GUARDED_BY(mu_) = false;
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_HEALTH_SERVICE_H_

#include "server/health_service.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace roboemu::server {

using grpc::health::v1::HealthCheckRequest;
using grpc::health::v1::HealthCheckResponse;

namespace {

std::vector<std::string> WithWholeServer(std::vector<std::string> services) {
  services.insert(services.begin(), "");
  return services;
}

}  // namespace

HealthServiceImpl::HealthServiceImpl(const std::vector<std::string>& services,
                                     absl::Duration poll)
    : services_(WithWholeServer(services)), poll_(poll) {}

HealthServiceImpl::ServingStatus HealthServiceImpl::StatusLocked(
    const std::string& service) const {
  if (std::find(services_.begin(), services_.end(), service) ==
      services_.end()) {
    return HealthCheckResponse::SERVICE_UNKNOWN;
  }
  return shut_down_ ? HealthCheckResponse::NOT_SERVING
                    : HealthCheckResponse::SERVING;
}

grpc::Status HealthServiceImpl::Check(grpc::ServerContext*,
                                      const HealthCheckRequest* request,
                                      HealthCheckResponse* response) {
  absl::MutexLock lock(&mu_);
  const ServingStatus status = StatusLocked(request->service());
  if (status == HealthCheckResponse::SERVICE_UNKNOWN) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND,
                        absl::StrCat("unknown service \"",
                                     request->service().substr(0, 64), "\""));
  }
  response->set_status(status);
  return grpc::Status::OK;
}

grpc::Status HealthServiceImpl::Watch(
    grpc::ServerContext* context, const HealthCheckRequest* request,
    grpc::ServerWriter<HealthCheckResponse>* writer) {
  bool sent = false;
  ServingStatus last = HealthCheckResponse::UNKNOWN;
  while (true) {
    ServingStatus status;
    bool done;
    {
      absl::MutexLock lock(&mu_);
      if (sent && !shut_down_) changed_.WaitWithTimeout(&mu_, poll_);
      status = StatusLocked(request->service());
      done = shut_down_;
    }
    // A cancelled watch is the client's choice, not a failure.
    if (context->IsCancelled()) return grpc::Status::OK;
    if (!sent || status != last) {
      HealthCheckResponse response;
      response.set_status(status);
      if (!writer->Write(response)) return grpc::Status::OK;
      sent = true;
      last = status;
    }
    if (done) return grpc::Status::OK;
  }
}

void HealthServiceImpl::Shutdown() {
  absl::MutexLock lock(&mu_);
  shut_down_ = true;
  changed_.SignalAll();
}

}  // namespace roboemu::server

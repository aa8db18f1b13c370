#include "server/rpc_log_interceptor.h"

#include <grpcpp/server_context.h>

#include <string>

#include "absl/status/status.h"
#include "server/log.h"

namespace roboemu::server {
namespace {

class RpcLogInterceptor : public grpc::experimental::Interceptor {
 public:
  explicit RpcLogInterceptor(grpc::experimental::ServerRpcInfo* info)
      : info_(info) {}

  void Intercept(
      grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_STATUS)) {
      const grpc::Status status = methods->GetSendStatus();
      if (!status.ok()) {
        const std::string peer = info_->server_context() != nullptr
                                     ? info_->server_context()->peer()
                                     : std::string();
        LogLine("rpc_failed")
            .Add("method", info_->method())
            .Add("code", absl::StatusCodeToString(static_cast<absl::StatusCode>(
                             status.error_code())))
            .Add("message", status.error_message())
            .Add("peer", peer)
            .Emit();
      }
    }
    methods->Proceed();
  }

 private:
  grpc::experimental::ServerRpcInfo* const info_;  // Not owned.
};

}  // namespace

grpc::experimental::Interceptor*
RpcLogInterceptorFactory::CreateServerInterceptor(
    grpc::experimental::ServerRpcInfo* info) {
  return new RpcLogInterceptor(info);
}

}  // namespace roboemu::server

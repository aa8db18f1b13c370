// A server interceptor that logs every failed call, whichever service
// handled it: one "rpc_failed" line (server/log.h) with the method, the
// status code, the message and the peer.
#ifndef ROBOEMU_SERVER_RPC_LOG_INTERCEPTOR_H_
#define ROBOEMU_SERVER_RPC_LOG_INTERCEPTOR_H_

#include <grpcpp/support/server_interceptor.h>

namespace roboemu::server {

// Install with ServerBuilder::experimental().SetInterceptorCreators().
// Thread-safe (gRPC creates one interceptor per call).
class RpcLogInterceptorFactory
    : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override;
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_RPC_LOG_INTERCEPTOR_H_

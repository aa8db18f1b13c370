// The one place where absl::Status and grpc::Status convert. The numeric
// codes map 1:1: Abseil's are tied to google.rpc.Code, as gRPC's are.
#ifndef ROBOEMU_SERVER_GRPC_STATUS_H_
#define ROBOEMU_SERVER_GRPC_STATUS_H_

#include <grpcpp/support/status.h>

#include "absl/status/status.h"

namespace roboemu::server {

// Returns `status` as a grpc::Status with the same code and message.
grpc::Status ToGrpcStatus(const absl::Status& status);

// Returns `status` as an absl::Status with the same code and message.
absl::Status FromGrpcStatus(const grpc::Status& status);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_GRPC_STATUS_H_

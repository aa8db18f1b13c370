// The one place where absl::Status and grpc::Status convert. The numeric
// codes map 1:1: Abseil's are tied to google.rpc.Code, as gRPC's are.
#ifndef ROBOEMU_API_GRPC_STATUS_H_
#define ROBOEMU_API_GRPC_STATUS_H_

#include <grpcpp/support/status.h>

#include "absl/status/status.h"

namespace roboemu::api {

// Returns `status` as a grpc::Status with the same code and message.
grpc::Status ToGrpcStatus(const absl::Status& status);

// Returns `status` as an absl::Status with the same code and message.
absl::Status FromGrpcStatus(const grpc::Status& status);

}  // namespace roboemu::api

#endif  // ROBOEMU_API_GRPC_STATUS_H_

// StatusIs / IsOk for grpc::Status, through the one conversion in
// api/grpc_status.h.
#ifndef ROBOEMU_TESTS_TESTING_GRPC_MATCHERS_H_
#define ROBOEMU_TESTS_TESTING_GRPC_MATCHERS_H_

#include <grpcpp/support/status.h>

#include "api/grpc_status.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::testing {

// Returns the absl::Status of a gRPC call, so the absl matchers apply:
// EXPECT_THAT(Rpc(stub->GetJob(&ctx, req, &job)), StatusIs(kNotFound)).
inline absl::Status Rpc(const grpc::Status& status) {
  return api::FromGrpcStatus(status);
}

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_GRPC_MATCHERS_H_

// gRPC calls in tests: StatusIs / IsOk for grpc::Status, through the one
// conversion in api/grpc_status.h, and CallRpc, the one way a test calls a
// unary RPC and checks its outcome.
#ifndef ROBOEMU_TESTS_TESTING_GRPC_MATCHERS_H_
#define ROBOEMU_TESTS_TESTING_GRPC_MATCHERS_H_

#include <grpcpp/client_context.h>
#include <grpcpp/support/status.h>

#include "absl/status/statusor.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "api/grpc_status.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::testing {

// Returns the absl::Status of a gRPC call, so the absl matchers apply:
// EXPECT_THAT(Rpc(reader->Finish()), StatusIs(kNotFound)).
inline absl::Status Rpc(const grpc::Status& status) {
  return api::FromGrpcStatus(status);
}

// Calls the unary RPC `method` of `stub` with a fresh context (deadline
// `timeout` from now); returns the response, or the call's status:
//   EXPECT_THAT(CallRpc(*trainer, &v1::Trainer::Stub::GetJob, request),
//               StatusIs(absl::StatusCode::kNotFound, HasSubstr("job")));
//   ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::Job job, CallRpc(...));
template <typename Stub, typename Request, typename Response>
absl::StatusOr<Response> CallRpc(
    Stub& stub,
    grpc::Status (Stub::*method)(grpc::ClientContext*, const Request&,
                                 Response*),
    const Request& request, absl::Duration timeout = absl::Seconds(60)) {
  grpc::ClientContext context;
  context.set_deadline(absl::ToChronoTime(absl::Now() + timeout));
  Response response;
  const absl::Status status = Rpc((stub.*method)(&context, request, &response));
  if (!status.ok()) return status;
  return response;
}

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_GRPC_MATCHERS_H_

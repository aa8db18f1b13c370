#include "api/grpc_status.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu::api {
namespace {

TEST(GrpcStatusTest, OkMapsToOk) {
  EXPECT_TRUE(ToGrpcStatus(absl::OkStatus()).ok());
  EXPECT_TRUE(FromGrpcStatus(grpc::Status::OK).ok());
}

// google.rpc.Code numbering, written out independently of both libraries.
TEST(GrpcStatusTest, EveryCodeMapsOneToOne) {
  const struct {
    absl::StatusCode absl_code;
    grpc::StatusCode grpc_code;
    int number;
  } cases[] = {
      {absl::StatusCode::kCancelled, grpc::StatusCode::CANCELLED, 1},
      {absl::StatusCode::kUnknown, grpc::StatusCode::UNKNOWN, 2},
      {absl::StatusCode::kInvalidArgument, grpc::StatusCode::INVALID_ARGUMENT,
       3},
      {absl::StatusCode::kDeadlineExceeded, grpc::StatusCode::DEADLINE_EXCEEDED,
       4},
      {absl::StatusCode::kNotFound, grpc::StatusCode::NOT_FOUND, 5},
      {absl::StatusCode::kAlreadyExists, grpc::StatusCode::ALREADY_EXISTS, 6},
      {absl::StatusCode::kPermissionDenied, grpc::StatusCode::PERMISSION_DENIED,
       7},
      {absl::StatusCode::kResourceExhausted,
       grpc::StatusCode::RESOURCE_EXHAUSTED, 8},
      {absl::StatusCode::kFailedPrecondition,
       grpc::StatusCode::FAILED_PRECONDITION, 9},
      {absl::StatusCode::kAborted, grpc::StatusCode::ABORTED, 10},
      {absl::StatusCode::kOutOfRange, grpc::StatusCode::OUT_OF_RANGE, 11},
      {absl::StatusCode::kUnimplemented, grpc::StatusCode::UNIMPLEMENTED, 12},
      {absl::StatusCode::kInternal, grpc::StatusCode::INTERNAL, 13},
      {absl::StatusCode::kUnavailable, grpc::StatusCode::UNAVAILABLE, 14},
      {absl::StatusCode::kDataLoss, grpc::StatusCode::DATA_LOSS, 15},
      {absl::StatusCode::kUnauthenticated, grpc::StatusCode::UNAUTHENTICATED,
       16},
  };
  for (const auto& c : cases) {
    const grpc::Status g = ToGrpcStatus(absl::Status(c.absl_code, "why"));
    EXPECT_EQ(g.error_code(), c.grpc_code) << c.number;
    EXPECT_EQ(static_cast<int>(g.error_code()), c.number);
    EXPECT_EQ(g.error_message(), "why");
    const absl::Status a = FromGrpcStatus(grpc::Status(c.grpc_code, "because"));
    EXPECT_EQ(a.code(), c.absl_code) << c.number;
    EXPECT_EQ(a.message(), "because");
  }
}

}  // namespace
}  // namespace roboemu::api

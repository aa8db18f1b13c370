#include "server/health_service.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/grpc_matchers.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::server {
namespace {

using ::grpc::health::v1::HealthCheckRequest;
using ::grpc::health::v1::HealthCheckResponse;
using ::roboemu::testing::IsOk;
using ::roboemu::testing::Rpc;
using ::roboemu::testing::StatusIs;

HealthCheckRequest For(const char* service) {
  HealthCheckRequest request;
  request.set_service(service);
  return request;
}

TEST(HealthServiceTest, ServingUntilShutdownThenNotServingForEveryName) {
  HealthServiceImpl health({"roboemu.v1.Trainer", "roboemu.v1.Emulators"});
  for (const bool shut_down : {false, true}) {
    if (shut_down) {
      health.Shutdown();
      health.Shutdown();  // idempotent
    }
    for (const char* service :
         {"", "roboemu.v1.Trainer", "roboemu.v1.Emulators"}) {
      const HealthCheckRequest request = For(service);
      HealthCheckResponse response;
      ASSERT_THAT(Rpc(health.Check(nullptr, &request, &response)), IsOk());
      EXPECT_EQ(response.status(), shut_down ? HealthCheckResponse::NOT_SERVING
                                             : HealthCheckResponse::SERVING)
          << service;
    }
  }
}

TEST(HealthServiceTest, UnknownServiceIsNotFoundNamingIt) {
  HealthServiceImpl health({"roboemu.v1.Trainer"});
  const HealthCheckRequest request = For("roboemu.v1.Nope");
  HealthCheckResponse response;
  EXPECT_THAT(Rpc(health.Check(nullptr, &request, &response)),
              StatusIs(absl::StatusCode::kNotFound,
                       "unknown service \"roboemu.v1.Nope\""));
}

}  // namespace
}  // namespace roboemu::server

// The whole in-process server: the standard health service and many
// clients of every service at once.
#include "server/server.h"

#include <grpcpp/client_context.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/support/byte_buffer.h>

#include <string>
#include <thread>
#include <vector>

#include "absl/synchronization/notification.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "tests/testing/grpc_matchers.h"
#include "tests/testing/rpc_requests.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/test_server.h"
#include "tests/testing/trainer_calls.h"

namespace roboemu::testing {
namespace {

class ServerTest : public ::testing::Test {
 protected:
  TestServer server_;
};

TEST_F(ServerTest, HealthServiceReportsServing) {
  grpc::GenericStub stub(server_.channel());
  grpc::ClientContext context;
  grpc::ByteBuffer request, response;
  grpc::Slice empty("");
  request = grpc::ByteBuffer(&empty, 1);
  absl::Notification done;
  grpc::Status status;
  stub.UnaryCall(&context, "/grpc.health.v1.Health/Check", grpc::StubOptions(),
                 &request, &response, [&](grpc::Status s) {
                   status = std::move(s);
                   done.Notify();
                 });
  done.WaitForNotification();
  ASSERT_THAT(Rpc(status), IsOk());
  std::vector<grpc::Slice> slices;
  ASSERT_TRUE(response.Dump(&slices).ok());
  std::string bytes;
  for (const grpc::Slice& s : slices) {
    bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  }
  // HealthCheckResponse{status: SERVING (1)}: field 1, varint 1.
  EXPECT_EQ(bytes, std::string("\x08\x01", 2));
}

// Shutdown tells a watcher NOT_SERVING and ends its stream, so the watch
// holds the server for none of its grace period.
TEST_F(ServerTest, ShutdownSendsNotServingToHealthWatchersAndEndsThem) {
  auto health = grpc::health::v1::Health::NewStub(server_.channel());
  grpc::ClientContext context;
  grpc::health::v1::HealthCheckRequest request;
  request.set_service("roboemu.v1.Emulators");
  auto reader = health->Watch(&context, request);
  grpc::health::v1::HealthCheckResponse response;
  ASSERT_TRUE(reader->Read(&response));
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  const absl::Time start = absl::Now();
  std::thread shutdown(
      [&] { server_.server().Shutdown(start + absl::Seconds(30)); });
  ASSERT_TRUE(reader->Read(&response));
  EXPECT_EQ(response.status(),
            grpc::health::v1::HealthCheckResponse::NOT_SERVING);
  EXPECT_FALSE(reader->Read(&response));
  EXPECT_THAT(Rpc(reader->Finish()), IsOk());
  shutdown.join();
  EXPECT_LT(absl::Now() - start, absl::Seconds(5));
}

TEST_F(ServerTest, HealthAnswersForTheServerAndEachServiceByName) {
  auto health = grpc::health::v1::Health::NewStub(server_.channel());
  for (const char* service : {"", "roboemu.v1.Trainer", "roboemu.v1.Emulators",
                              "roboemu.v1.Simulator"}) {
    grpc::health::v1::HealthCheckRequest request;
    request.set_service(service);
    ROBOEMU_ASSERT_OK_AND_ASSIGN(
        grpc::health::v1::HealthCheckResponse response,
        CallRpc(*health, &grpc::health::v1::Health::Stub::Check, request));
    EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING)
        << service;
  }
  grpc::health::v1::HealthCheckRequest unknown;
  unknown.set_service("roboemu.v1.Nope");
  EXPECT_THAT(CallRpc(*health, &grpc::health::v1::Health::Stub::Check, unknown),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_F(ServerTest, ConcurrentClientsOfEveryServiceGetConsistentAnswers) {
  const std::string model_id =
      TrainModel(server_.trainer().get(), SmallJob(10));
  ASSERT_FALSE(model_id.empty());
  auto emulators = server_.emulators();
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::QueryResponse expected,
                               CallRpc(*emulators, &v1::Emulators::Stub::Query,
                                       QueryRows(model_id, 5, 3)));
  std::vector<std::thread> threads;
  std::vector<int> failures(8, 0);
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      auto emulators = server_.emulators();
      auto simulator = server_.simulator();
      auto trainer = server_.trainer();
      for (int i = 0; i < 10; ++i) {
        absl::StatusOr<v1::QueryResponse> got = CallRpc(
            *emulators, &v1::Emulators::Stub::Query, QueryRows(model_id, 5, 3));
        if (!got.ok() ||
            got->outputs(4).values(33) != expected.outputs(4).values(33)) {
          ++failures[t];
        }
        absl::StatusOr<v1::DescribeVehicleResponse> vehicle =
            CallRpc(*simulator, &v1::Simulator::Stub::DescribeVehicle,
                    v1::DescribeVehicleRequest());
        if (!vehicle.ok() || vehicle->sensors_size() != 34) ++failures[t];
        absl::StatusOr<v1::ListJobsResponse> jobs = CallRpc(
            *trainer, &v1::Trainer::Stub::ListJobs, v1::ListJobsRequest());
        if (!jobs.ok() || jobs->jobs_size() != 1) ++failures[t];
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < 8; ++t) EXPECT_EQ(failures[t], 0) << "client " << t;
}

}  // namespace
}  // namespace roboemu::testing

// The child-process launcher against the real roboemu-server binary.
#include "client/server_process.h"

#include <signal.h>

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "tests/testing/temp_dir.h"

namespace roboemu::client {
namespace {

using ::grpc::health::v1::Health;
using ::grpc::health::v1::HealthCheckRequest;
using ::grpc::health::v1::HealthCheckResponse;
using ::testing::HasSubstr;

ServerProcess::Options ServerOptions(const roboemu::testing::TempDir& dir) {
  ServerProcess::Options options;
  options.binary = ROBOEMU_SERVER_BINARY;
  options.flags = {"--db=:memory:", "--threads=1"};
  options.scratch_dir = dir.path();
  return options;
}

TEST(ServerProcessTest, ServesOnItsPortAndTerminatesCleanly) {
  roboemu::testing::TempDir dir;
  ServerProcess::Options options = ServerOptions(dir);
  options.stderr_path = dir.File("server.log");
  absl::StatusOr<std::unique_ptr<ServerProcess>> server =
      ServerProcess::Start(options);
  ASSERT_TRUE(server.ok()) << server.status();
  EXPECT_GT((*server)->port(), 0);
  EXPECT_EQ((*server)->address(),
            absl::StrCat("127.0.0.1:", (*server)->port()));
  auto stub = Health::NewStub((*server)->channel());
  grpc::ClientContext context;
  HealthCheckResponse response;
  ASSERT_TRUE(stub->Check(&context, HealthCheckRequest(), &response).ok());
  EXPECT_EQ(response.status(), HealthCheckResponse::SERVING);
  stub.reset();
  absl::StatusOr<int> code = (*server)->Terminate();
  ASSERT_TRUE(code.ok()) << code.status();
  EXPECT_EQ(*code, 0);
  EXPECT_EQ((*server)->pid(), -1);
  // Its stderr went to the log, not to ours.
  std::ifstream log(options.stderr_path);
  std::stringstream text;
  text << log.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("roboemu-server"));
  EXPECT_EQ((*server)->Terminate().status().code(),
            absl::StatusCode::kFailedPrecondition);
}

TEST(ServerProcessTest, KillReapsTheChild) {
  roboemu::testing::TempDir dir;
  absl::StatusOr<std::unique_ptr<ServerProcess>> server =
      ServerProcess::Start(ServerOptions(dir));
  ASSERT_TRUE(server.ok()) << server.status();
  const pid_t pid = (*server)->pid();
  (*server)->Kill();
  EXPECT_EQ((*server)->pid(), -1);
  // Reaped: no such process any more.
  EXPECT_EQ(kill(pid, 0), -1);
}

TEST(ServerProcessTest, ChildThatExitsEarlyIsUnavailable) {
  roboemu::testing::TempDir dir;
  ServerProcess::Options options = ServerOptions(dir);
  options.flags.push_back("--no_such_flag");
  options.stderr_path = dir.File("server.log");
  absl::StatusOr<std::unique_ptr<ServerProcess>> server =
      ServerProcess::Start(options);
  EXPECT_EQ(server.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(server.status().message(), HasSubstr("exited before serving"));
}

}  // namespace
}  // namespace roboemu::client

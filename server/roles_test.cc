// The role table, token files and the gRPC token processor's role check.
#include "server/roles.h"

#include <google/protobuf/descriptor.h>

#include <map>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "roboemu/v1/emulators.pb.h"
#include "roboemu/v1/simulator.pb.h"
#include "roboemu/v1/trainer.pb.h"
#include "server/auth.h"
#include "server/token_table.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::testing::HasSubstr;

TEST(RolesTest, NamesRoundTrip) {
  for (Role role : {Role::kViewer, Role::kTrainer, Role::kAdmin}) {
    EXPECT_EQ(ParseRole(RoleName(role)), role);
  }
  EXPECT_EQ(ParseRole("root"), std::nullopt);
  EXPECT_EQ(ParseRole("Admin"), std::nullopt);
}

// Every RPC of the three services, with the least role it needs: a new
// RPC fails here until it is given a row in the table on purpose.
TEST(RolesTest, EveryMethodHasItsRole) {
  const std::map<std::string, Role> expected = {
      {"roboemu.v1.Trainer/StartJob", Role::kTrainer},
      {"roboemu.v1.Trainer/StopJob", Role::kTrainer},
      {"roboemu.v1.Trainer/GetJob", Role::kViewer},
      {"roboemu.v1.Trainer/ListJobs", Role::kViewer},
      {"roboemu.v1.Trainer/DeleteJob", Role::kAdmin},
      {"roboemu.v1.Trainer/WatchJob", Role::kViewer},
      {"roboemu.v1.Trainer/ResumeJob", Role::kTrainer},
      {"roboemu.v1.Trainer/ServerStatus", Role::kViewer},
      {"roboemu.v1.Emulators/ListModels", Role::kViewer},
      {"roboemu.v1.Emulators/GetModel", Role::kViewer},
      {"roboemu.v1.Emulators/Query", Role::kViewer},
      {"roboemu.v1.Emulators/QueryStream", Role::kViewer},
      {"roboemu.v1.Emulators/DeleteModel", Role::kAdmin},
      {"roboemu.v1.Emulators/ExportModel", Role::kViewer},
      {"roboemu.v1.Emulators/ImportModel", Role::kTrainer},
      {"roboemu.v1.Simulator/DescribeVehicle", Role::kViewer},
      {"roboemu.v1.Simulator/SimulateSensors", Role::kViewer},
      {"roboemu.v1.Simulator/SimulateDynamics", Role::kViewer},
      {"roboemu.v1.Simulator/Rollout", Role::kViewer},
  };
  const google::protobuf::FileDescriptor* files[] = {
      v1::StartJobRequest::descriptor()->file(),
      v1::QueryRequest::descriptor()->file(),
      v1::RolloutRequest::descriptor()->file()};
  int methods = 0;
  for (const google::protobuf::FileDescriptor* file : files) {
    for (int s = 0; s < file->service_count(); ++s) {
      const google::protobuf::ServiceDescriptor* service = file->service(s);
      for (int m = 0; m < service->method_count(); ++m) {
        const std::string name =
            service->full_name() + "/" + service->method(m)->name();
        ++methods;
        const auto it = expected.find(name);
        ASSERT_NE(it, expected.end()) << name << " has no expected role";
        EXPECT_EQ(MinimumRole(name), it->second) << name;
        EXPECT_EQ(MinimumRole("/" + name), it->second) << name;
      }
    }
  }
  EXPECT_EQ(methods, static_cast<int>(expected.size()));
  EXPECT_EQ(MinimumRole(kMetricsMethod), Role::kViewer);
  EXPECT_EQ(MinimumRole("grpc.reflection.v1alpha.ServerReflection/"
                        "ServerReflectionInfo"),
            Role::kViewer);
  // Unknown methods, and a service name that only starts like a known one.
  EXPECT_EQ(MinimumRole("roboemu.v1.Trainer/Unknown"), Role::kAdmin);
  EXPECT_EQ(MinimumRole("roboemu.v1.SimulatorX/Rollout"), Role::kAdmin);
}

TEST(RolesTest, CheckRoleNamesRoleAndMethod) {
  EXPECT_THAT(CheckRole(Role::kViewer, "/roboemu.v1.Trainer/StartJob"),
              StatusIs(absl::StatusCode::kPermissionDenied,
                       HasSubstr("role viewer may not call "
                                 "roboemu.v1.Trainer/StartJob")));
  EXPECT_THAT(CheckRole(Role::kTrainer, "roboemu.v1.Trainer/DeleteJob"),
              StatusIs(absl::StatusCode::kPermissionDenied,
                       HasSubstr("role trainer may not call "
                                 "roboemu.v1.Trainer/DeleteJob")));
  EXPECT_THAT(CheckRole(Role::kTrainer, "roboemu.v1.Trainer/StartJob"), IsOk());
  EXPECT_THAT(CheckRole(Role::kAdmin, "roboemu.v1.Trainer/DeleteJob"), IsOk());
  EXPECT_THAT(CheckRole(Role::kViewer, kMetricsMethod), IsOk());
}

TEST(TokenTableTest, BareTokenIsAdmin) {
  absl::StatusOr<TokenTable> table = TokenTable::Parse("  s3cret \n", "f");
  ASSERT_THAT(table, IsOk());
  EXPECT_EQ(table->Find("s3cret"), Role::kAdmin);
  EXPECT_EQ(table->Find("s3cre"), std::nullopt);
}

TEST(TokenTableTest, TokenRoleLines) {
  absl::StatusOr<TokenTable> table = TokenTable::Parse(
      "# dashboard readers\nv1ew viewer\n\nt4rain\ttrainer\nadm1n admin\n",
      "f");
  ASSERT_THAT(table, IsOk());
  EXPECT_EQ(table->Find("v1ew"), Role::kViewer);
  EXPECT_EQ(table->Find("t4rain"), Role::kTrainer);
  EXPECT_EQ(table->Find("adm1n"), Role::kAdmin);
  EXPECT_EQ(table->Find("viewer"), std::nullopt);
  EXPECT_EQ(table->Find("# dashboard readers"), std::nullopt);
}

TEST(TokenTableTest, BadFilesNameTheLine) {
  EXPECT_THAT(TokenTable::Parse("a viewer\nb root\n", "tokens.txt"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("tokens.txt line 2: unknown role \"root\"")));
  EXPECT_THAT(TokenTable::Parse("a viewer extra\n", "f"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("f line 1: must be \"TOKEN\" or")));
  EXPECT_THAT(TokenTable::Parse("a viewer\na admin\n", "f"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("f line 2: token: listed twice")));
  EXPECT_THAT(TokenTable::Parse("# only a comment\n", "f"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("holds no token")));
}

TEST(TokenTableTest, AuthenticateBearerHeader) {
  absl::StatusOr<TokenTable> table = TokenTable::Parse("v1ew viewer\n", "f");
  ASSERT_THAT(table, IsOk());
  const std::string right = "Bearer v1ew", wrong = "Bearer v1eW",
                    no_scheme = "v1ew";
  EXPECT_EQ(table->Authenticate(&right).value_or(Role::kAdmin), Role::kViewer);
  EXPECT_THAT(table->Authenticate(&wrong).status(),
              StatusIs(absl::StatusCode::kUnauthenticated));
  EXPECT_THAT(table->Authenticate(&no_scheme).status(),
              StatusIs(absl::StatusCode::kUnauthenticated));
  EXPECT_THAT(
      table->Authenticate(nullptr).status(),
      StatusIs(absl::StatusCode::kUnauthenticated, HasSubstr("missing")));
}

TEST(TokenTableTest, EffectiveTokensAddTheEnvironmentTokenAsAdmin) {
  SecurityOptions options;
  options.token = "env-token";
  ASSERT_THAT(options.tokens.Add("v1ew", Role::kViewer), IsOk());
  const TokenTable tokens = EffectiveTokens(options);
  EXPECT_EQ(tokens.Find("env-token"), Role::kAdmin);
  EXPECT_EQ(tokens.Find("v1ew"), Role::kViewer);
  EXPECT_TRUE(EffectiveTokens(SecurityOptions()).empty());
}

TEST(TokenAuthProcessorTest, EnforcesTheRoleTable) {
  absl::StatusOr<TokenTable> table =
      TokenTable::Parse("v1ew viewer\nt4rain trainer\n", "f");
  ASSERT_THAT(table, IsOk());
  TokenAuthProcessor processor(*std::move(table));
  auto process = [&](const std::string& path, const std::string& auth) {
    grpc::AuthMetadataProcessor::InputMetadata input;
    input.emplace(":path", path);
    input.emplace("authorization", auth);
    grpc::AuthMetadataProcessor::OutputMetadata consumed, response;
    return processor.Process(input, nullptr, &consumed, &response);
  };
  EXPECT_TRUE(process("/roboemu.v1.Trainer/ListJobs", "Bearer v1ew").ok());
  const grpc::Status denied =
      process("/roboemu.v1.Trainer/StartJob", "Bearer v1ew");
  EXPECT_EQ(denied.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_THAT(denied.error_message(), HasSubstr("role viewer may not call "
                                                "roboemu.v1.Trainer/StartJob"));
  EXPECT_TRUE(process("/roboemu.v1.Trainer/StartJob", "Bearer t4rain").ok());
  EXPECT_EQ(
      process("/roboemu.v1.Trainer/DeleteJob", "Bearer t4rain").error_code(),
      grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(
      process("/roboemu.v1.Trainer/ListJobs", "Bearer nobody").error_code(),
      grpc::StatusCode::UNAUTHENTICATED);
}

}  // namespace
}  // namespace roboemu::server

#include "server/auth.h"

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::testing::HasSubstr;

TEST(ConstantTimeEqualsTest, EqualStrings) {
  EXPECT_TRUE(ConstantTimeEquals("", ""));
  EXPECT_TRUE(ConstantTimeEquals("s3cret", "s3cret"));
}

TEST(ConstantTimeEqualsTest, DifferentStrings) {
  EXPECT_FALSE(ConstantTimeEquals("s3cret", "s3creT"));  // last byte
  EXPECT_FALSE(ConstantTimeEquals("s3cret", "S3cret"));  // first byte
  EXPECT_FALSE(ConstantTimeEquals("s3cret", "s3cre"));   // prefix
  EXPECT_FALSE(ConstantTimeEquals("s3cre", "s3cret"));
  EXPECT_FALSE(ConstantTimeEquals("", "x"));
  // A NUL byte is a byte like any other, not a terminator.
  EXPECT_FALSE(ConstantTimeEquals(std::string("ab\0", 3), "ab"));
}

TEST(IsLoopbackAddressTest, Loopback) {
  for (const char* address :
       {"127.0.0.1:50051", "127.1.2.3:0", "localhost:50051", "LOCALHOST:1",
        "[::1]:50051", "unix:/run/roboemu.sock"}) {
    EXPECT_TRUE(IsLoopbackAddress(address)) << address;
  }
}

TEST(IsLoopbackAddressTest, NotLoopback) {
  for (const char* address :
       {"0.0.0.0:50051", "[::]:50051", "10.0.0.5:50051", "128.0.0.1:1",
        "example.com:50051", "127.0.0.1.example.com:1", "127.0.0.256:1",
        ":50051"}) {
    EXPECT_FALSE(IsLoopbackAddress(address)) << address;
  }
}

SecurityOptions Tls(std::string token) {
  SecurityOptions options;
  options.tls_cert_path = "cert.pem";
  options.tls_key_path = "key.pem";
  options.token = std::move(token);
  return options;
}

TEST(CheckSecurityTest, LoopbackNeedsNothing) {
  EXPECT_THAT(CheckSecurity("127.0.0.1:0", SecurityOptions()), IsOk());
  EXPECT_THAT(CheckSecurity("", SecurityOptions()), IsOk());
}

TEST(CheckSecurityTest, NonLoopbackNeedsTlsAndToken) {
  EXPECT_THAT(CheckSecurity("0.0.0.0:50051", SecurityOptions()),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       HasSubstr("0.0.0.0:50051 is not a loopback address")));
  EXPECT_THAT(
      CheckSecurity("0.0.0.0:50051", Tls("")),
      StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("--insecure")));
  EXPECT_THAT(CheckSecurity("0.0.0.0:50051", Tls("t")), IsOk());
}

TEST(CheckSecurityTest, InsecureAllowsNonLoopback) {
  SecurityOptions options;
  options.insecure = true;
  EXPECT_THAT(CheckSecurity("0.0.0.0:50051", options), IsOk());
}

TEST(CheckSecurityTest, CertAndKeyTogether) {
  SecurityOptions options;
  options.tls_cert_path = "cert.pem";
  EXPECT_THAT(CheckSecurity("127.0.0.1:0", options),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("tls_cert, tls_key")));
}

TEST(CheckSecurityTest, TokenNeedsTls) {
  SecurityOptions options;
  options.token = "t";
  options.insecure = true;
  EXPECT_THAT(
      CheckSecurity("127.0.0.1:0", options),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("needs TLS")));
}

TEST(TokenAuthProcessorTest, ChecksBearerTokenExceptForHealth) {
  TokenAuthProcessor processor("s3cret");
  const std::string trainer_path = "/roboemu.v1.Trainer/ListJobs";
  const std::string health_path = "/grpc.health.v1.Health/Check";
  const std::string path_key = ":path";
  const std::string auth_key = "authorization";
  const std::string right = "Bearer s3cret";
  const std::string wrong = "Bearer s3creT";
  const std::string no_scheme = "s3cret";
  auto process = [&](const std::string& path, const std::string* auth) {
    grpc::AuthMetadataProcessor::InputMetadata input;
    input.emplace(path_key, path);
    if (auth != nullptr) input.emplace(auth_key, *auth);
    grpc::AuthMetadataProcessor::OutputMetadata consumed, response;
    return processor.Process(input, nullptr, &consumed, &response).error_code();
  };
  EXPECT_EQ(process(trainer_path, &right), grpc::StatusCode::OK);
  EXPECT_EQ(process(trainer_path, &wrong), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(process(trainer_path, &no_scheme),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(process(trainer_path, nullptr), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(process(health_path, nullptr), grpc::StatusCode::OK);
}

}  // namespace
}  // namespace roboemu::server

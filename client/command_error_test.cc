#include "client/command_error.h"

#include "client/json_output.h"
#include "gmock/gmock.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"

namespace roboemu::client {
namespace {

TEST(CommandErrorTest, ErrorJsonHasTheCodeNameAndTheMessage) {
  EXPECT_EQ(
      ErrorJson(absl::NotFoundError("job \"x\" not found")),
      R"({"error":{"code":"NOT_FOUND","message":"job \"x\" not found"}})");
  // Any message stays valid JSON: a parser gets it back.
  const std::string message = "a\\b\n\tc\x01 é";
  google::protobuf::Struct parsed;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(
                  ErrorJson(absl::InvalidArgumentError(message)), &parsed)
                  .ok());
  const google::protobuf::Struct& error =
      parsed.fields().at("error").struct_value();
  EXPECT_EQ(error.fields().at("code").string_value(), "INVALID_ARGUMENT");
  EXPECT_EQ(error.fields().at("message").string_value(), message);
}

TEST(CommandErrorTest, ExitCodes) {
  EXPECT_EQ(ReportError(UsageError(absl::InvalidArgumentError("x")), false), 2);
  EXPECT_EQ(ReportError(ServerError(absl::NotFoundError("x")), false), 1);
  EXPECT_EQ(ExitCode(absl::OkStatus()), 0);
  EXPECT_EQ(ExitCode(absl::NotFoundError("x")), 2);
  EXPECT_EQ(ExitCode(absl::DataLossError("x")), 1);
}

}  // namespace
}  // namespace roboemu::client

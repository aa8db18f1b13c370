#include "api/json_text.h"

#include "gtest/gtest.h"

namespace roboemu::api {
namespace {

TEST(JsonStringTest, QuotesAndEscapesLikeTheProtoMapping) {
  EXPECT_EQ(JsonString(""), "\"\"");
  EXPECT_EQ(JsonString("plain"), "\"plain\"");
  EXPECT_EQ(JsonString("a \"b\" \\ c"), "\"a \\\"b\\\" \\\\ c\"");
  EXPECT_EQ(JsonString("line\nnext\ttab"), "\"line\\nnext\\ttab\"");
  EXPECT_EQ(JsonString(std::string("nul\0x", 5)), "\"nul\\u0000x\"");
}

}  // namespace
}  // namespace roboemu::api

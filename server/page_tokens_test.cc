#include "server/page_tokens.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::testing::StartsWith;

TEST(PageTokenTest, RoundTripsAndRejectsGarbage) {
  const absl::Time t = absl::FromUnixMicros(1234567);
  auto cursor =
      CursorFromPageToken(CursorToPageToken(t, "job-1/x"), "page_token");
  ASSERT_THAT(cursor, IsOk());
  EXPECT_EQ(cursor->create_time, t);
  EXPECT_EQ(cursor->id, "job-1/x");
  EXPECT_THAT(
      CursorFromPageToken("garbage", "page_token"),
      StatusIs(absl::StatusCode::kInvalidArgument, StartsWith("page_token:")));
}

}  // namespace
}  // namespace roboemu::server

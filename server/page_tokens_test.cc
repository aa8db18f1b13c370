#include "server/page_tokens.h"

#include <string>
#include <vector>

#include "api/time_conversions.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "roboemu/v1/trainer.pb.h"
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

v1::Job JobOf(const std::string& id, int64_t micros, size_t error_bytes) {
  v1::Job job;
  job.set_id(id);
  api::TimeToProto(absl::FromUnixMicros(micros), job.mutable_create_time());
  job.set_error(std::string(error_bytes, 'e'));
  return job;
}

TEST(FillPageTest, TakesAtMostTheLimitAndPointsPastTheLastTaken) {
  google::protobuf::RepeatedPtrField<v1::Job> page;
  const std::string token =
      FillPage(std::vector<v1::Job>{JobOf("c", 3, 0), JobOf("b", 2, 0),
                                    JobOf("a", 1, 0)},
               2, &page);
  ASSERT_EQ(page.size(), 2);
  EXPECT_EQ(page.Get(1).id(), "b");
  EXPECT_EQ(token, CursorToPageToken(absl::FromUnixMicros(2), "b"));
  google::protobuf::RepeatedPtrField<v1::Job> all;
  EXPECT_EQ(FillPage(std::vector<v1::Job>{JobOf("a", 1, 0)}, 2, &all), "");
  EXPECT_EQ(all.size(), 1);
}

TEST(FillPageTest, StopsBeforeThePageOutgrowsTheReceiveLimit) {
  // 1.5 MB each: two fit in kMaxPageBytes, three would not.
  google::protobuf::RepeatedPtrField<v1::Job> page;
  const std::string token = FillPage(
      std::vector<v1::Job>{JobOf("c", 3, 1500000), JobOf("b", 2, 1500000),
                           JobOf("a", 1, 1500000)},
      1000, &page);
  ASSERT_EQ(page.size(), 2);
  EXPECT_EQ(token, CursorToPageToken(absl::FromUnixMicros(2), "b"));
  v1::ListJobsResponse response;
  *response.mutable_jobs() = page;
  response.set_next_page_token(token);
  EXPECT_LE(response.ByteSizeLong(), size_t{4} << 20);
  // One item is always taken, whatever its size, so paging moves on.
  google::protobuf::RepeatedPtrField<v1::Job> big;
  FillPage(std::vector<v1::Job>{JobOf("z", 9, 5000000)}, 10, &big);
  EXPECT_EQ(big.size(), 1);
}

}  // namespace
}  // namespace roboemu::server

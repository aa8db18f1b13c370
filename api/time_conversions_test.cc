#include "api/time_conversions.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu::api {
namespace {

TEST(TimeTest, TimestampRoundTripAndUnset) {
  google::protobuf::Timestamp ts;
  TimeToProto(absl::FromUnixMicros(-1500001), &ts);
  EXPECT_EQ(ts.seconds(), -2);
  EXPECT_EQ(ts.nanos(), 499999000);
  EXPECT_EQ(TimeFromProto(ts), absl::FromUnixMicros(-1500001));
  TimeToProto(absl::InfinitePast(), &ts);
  EXPECT_EQ(ts.seconds(), 0);
  EXPECT_EQ(TimeFromProto(ts), absl::InfinitePast());
}

}  // namespace
}  // namespace roboemu::api

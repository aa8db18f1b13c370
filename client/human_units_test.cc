#include "client/human_units.h"

#include "gtest/gtest.h"

namespace roboemu::client {
namespace {

TEST(HumanDurationTest, SecondsMinutesAndHours) {
  EXPECT_EQ(HumanDuration(0), "0.0s");
  EXPECT_EQ(HumanDuration(7.25), "7.2s");
  EXPECT_EQ(HumanDuration(59.94), "59.9s");
  EXPECT_EQ(HumanDuration(60), "1m00s");
  EXPECT_EQ(HumanDuration(245.9), "4m05s");
  EXPECT_EQ(HumanDuration(3599), "59m59s");
  EXPECT_EQ(HumanDuration(3723), "1h02m03s");
  EXPECT_EQ(HumanDuration(90000), "25h00m00s");
}

TEST(HumanBytesTest, BinaryUnitsWithOneDecimal) {
  EXPECT_EQ(HumanBytes(0), "0 B");
  EXPECT_EQ(HumanBytes(1023), "1023 B");
  EXPECT_EQ(HumanBytes(1024), "1.0 KiB");
  EXPECT_EQ(HumanBytes(1536), "1.5 KiB");
  EXPECT_EQ(HumanBytes(12 * 1024 * 1024), "12.0 MiB");
  EXPECT_EQ(HumanBytes(int64_t{3} << 40), "3.0 TiB");
  EXPECT_EQ(HumanBytes(int64_t{2048} << 40), "2048.0 TiB");
}

}  // namespace
}  // namespace roboemu::client

#include "server/log.h"

#include <cmath>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu::server {
namespace {

using ::testing::MatchesRegex;

TEST(QuoteLogValueTest, PlainTokensStayBare) {
  EXPECT_EQ(QuoteLogValue("job-12ab"), "job-12ab");
  EXPECT_EQ(QuoteLogValue("ipv4:127.0.0.1:5000"), "ipv4:127.0.0.1:5000");
}

TEST(QuoteLogValueTest, AnythingElseIsQuotedWithEscapes) {
  EXPECT_EQ(QuoteLogValue(""), "\"\"");
  EXPECT_EQ(QuoteLogValue("two words"), "\"two words\"");
  EXPECT_EQ(QuoteLogValue("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(QuoteLogValue("k=v"), "\"k=v\"");
  EXPECT_EQ(QuoteLogValue("\xc3\xa9\x01"), "\"\\xc3\\xa9\\x01\"");
}

TEST(QuoteLogValueTest, ANewlineCannotForgeALine) {
  const std::string quoted =
      QuoteLogValue("x\nts=2026-01-01T00:00:00Z event=job_finished\r\t");
  EXPECT_EQ(quoted.find('\n'), std::string::npos);
  EXPECT_EQ(quoted, "\"x\\nts=2026-01-01T00:00:00Z event=job_finished\\r\\t\"");
}

TEST(QuoteLogValueTest, LongValuesAreCutAndMarked) {
  const std::string quoted = QuoteLogValue(std::string(300, 'a'));
  EXPECT_EQ(quoted, "\"" + std::string(kMaxLogValueBytes, 'a') + "...\"");
  EXPECT_EQ(QuoteLogValue("abcdef", 3), "\"abc...\"");
}

TEST(LogLineTest, TimestampEventAndFieldsInOrder) {
  LogLine line("job_finished");
  line.Add("job", "job-1")
      .Add("state", "SUCCEEDED")
      .Add("cycles", 5)
      .Add("rms_pct", 1.5)
      .Add("name", "my job");
  EXPECT_THAT(line.text(),
              MatchesRegex("ts=[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:"
                           "[0-9]{2}\\.[0-9]{6}Z event=job_finished job=job-1 "
                           "state=SUCCEEDED cycles=5 rms_pct=1.5 "
                           "name=\"my job\""));
}

TEST(LogLineTest, NonFiniteNumbersAreWords) {
  LogLine line("e");
  line.Add("a", std::nan("")).Add("b", 1.0 / 0.0).Add("c", -1.0 / 0.0);
  EXPECT_THAT(line.text(), ::testing::EndsWith(" a=nan b=inf c=-inf"));
}

}  // namespace
}  // namespace roboemu::server

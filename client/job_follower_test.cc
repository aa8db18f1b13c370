// What `watch` and `train --watch` print as a job's points arrive, with a
// fake clock: no test sleeps.
#include "client/job_follower.h"

#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_split.h"
#include "client/progress_throttle.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"

namespace roboemu::client {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A clock that stands still until the test moves it.
struct FakeClock {
  absl::Time now = absl::FromUnixSeconds(1000);
  Clock AsClock() {
    return [this] { return now; };
  }
};

v1::CurvePoint Point(int cycle) {
  v1::CurvePoint p;
  p.set_cycle(cycle);
  p.set_train_rms_pct(100.0 / cycle);
  p.set_test_rms_pct(120.0 / cycle);
  return p;
}

v1::Job FinishedJob() {
  v1::Job job;
  job.set_id("job-1");
  job.set_state(v1::JOB_STATE_SUCCEEDED);
  job.set_cycles(1000);
  return job;
}

WatchPrinter::Options Plain(std::ostream* out, FakeClock* clock) {
  WatchPrinter::Options options;
  options.mode = WatchMode::kPlain;
  options.out = out;
  options.clock = clock->AsClock();
  return options;
}

std::vector<std::string> Lines(const std::string& text) {
  return absl::StrSplit(text, '\n', absl::SkipEmpty());
}

TEST(ProgressThrottleTest, FirstThenOneASecondThenTheLast) {
  FakeClock clock;
  ProgressThrottle throttle(absl::Seconds(1), clock.AsClock());
  EXPECT_EQ(throttle.Offer("a"), "a");
  clock.now += absl::Milliseconds(999);
  EXPECT_EQ(throttle.Offer("b"), std::nullopt);
  clock.now += absl::Milliseconds(1);
  EXPECT_EQ(throttle.Offer("c"), "c");
  EXPECT_EQ(throttle.Finish(), std::nullopt);  // c was printed
  clock.now += absl::Milliseconds(10);
  EXPECT_EQ(throttle.Offer("d"), std::nullopt);
  EXPECT_EQ(throttle.Offer("e"), std::nullopt);
  EXPECT_EQ(throttle.Finish(), "e");
  EXPECT_EQ(throttle.Finish(), std::nullopt);
}

// A thousand cycles, 10 ms apart, into a pipe: the lines of cycles 1, 101,
// ..., 901 (each a second after the one before) and of cycle 1000, then
// the chart and the summary.
TEST(WatchPrinterTest, PlainPrintsAtMostOneLineASecondAndTheLast) {
  FakeClock clock;
  std::ostringstream out;
  WatchPrinter::Options options = Plain(&out, &clock);
  WatchPrinter printer(options);
  printer.Start();
  for (int cycle = 1; cycle <= 1000; ++cycle) {
    printer.OnPoint(Point(cycle));
    clock.now += absl::Milliseconds(10);
  }
  printer.OnFinal(FinishedJob());
  std::vector<int> cycles;
  for (const std::string& line : Lines(out.str())) {
    if (absl::StartsWith(line, "cycle ")) {
      cycles.push_back(std::stoi(line.substr(6)));
    }
  }
  EXPECT_THAT(cycles, ElementsAre(1, 101, 201, 301, 401, 501, 601, 701, 801,
                                  901, 1000));
  EXPECT_THAT(out.str(), HasSubstr("* train rms_pct"));
  EXPECT_EQ(
      Lines(out.str()).back().rfind("job job-1 succeeded: 1000 cycles", 0), 0u);
  EXPECT_EQ(printer.curve().cycle.size(), 1000u);
  EXPECT_EQ(printer.curve().train_rms_pct[499], 100.0 / 500);
}

TEST(WatchPrinterTest, JsonPrintsEveryPointThenTheJob) {
  std::ostringstream out;
  WatchPrinter::Options options;
  options.mode = WatchMode::kJson;
  options.out = &out;
  WatchPrinter printer(options);
  printer.Start();
  for (int cycle = 1; cycle <= 3; ++cycle) printer.OnPoint(Point(cycle));
  printer.OnFinal(FinishedJob());
  const std::vector<std::string> lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 4u) << out.str();
  for (int i = 0; i < 3; ++i) {
    v1::CurvePoint p;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(lines[i], &p).ok())
        << lines[i];
    EXPECT_EQ(p.cycle(), i + 1);
    EXPECT_EQ(p.train_rms_pct(), 100.0 / (i + 1));
    EXPECT_THAT(lines[i], HasSubstr("\"train_rms_pct\""));  // proto names
  }
  v1::Job job;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(lines[3], &job).ok());
  EXPECT_EQ(job.id(), "job-1");
  EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED);
}

TEST(WatchPrinterTest, SilentPrintsNothingButKeepsTheCurve) {
  std::ostringstream out;
  WatchPrinter::Options options;
  options.out = &out;
  WatchPrinter printer(options);
  printer.Start();
  printer.OnPoint(Point(1));
  printer.OnPoint(Point(2));
  printer.OnFinal(FinishedJob());
  EXPECT_EQ(out.str(), "");
  EXPECT_THAT(printer.curve().cycle, ElementsAre(1, 2));
  EXPECT_THAT(printer.curve().test_rms_pct, ElementsAre(120, 60));
}

TEST(WatchPrinterTest, PlainWithoutSummaryEndsWithTheLastLine) {
  FakeClock clock;
  std::ostringstream out;
  WatchPrinter::Options options = Plain(&out, &clock);
  options.summary = false;
  options.line = [](const v1::CurvePoint& p) {
    return "[job] cycle " + std::to_string(p.cycle());
  };
  WatchPrinter printer(options);
  for (int cycle = 1; cycle <= 5; ++cycle) printer.OnPoint(Point(cycle));
  printer.OnFinal(FinishedJob());
  EXPECT_THAT(Lines(out.str()), ElementsAre("[job] cycle 1", "[job] cycle 5"));
}

}  // namespace
}  // namespace roboemu::client

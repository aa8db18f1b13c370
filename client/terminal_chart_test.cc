#include "client/terminal_chart.h"

#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "client/curve_chart.h"
#include "client/log_chart.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu::client {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(LogRangeTest, WidensToPowersOfTenAndSkipsWhatIsNotDrawable) {
  const struct {
    const char* name;
    std::vector<double> cycle;
    std::vector<double> train_rms_pct;
    std::vector<double> test_rms_pct;
    bool drawable;
    double lo, hi;
  } cases[] = {
      // The test curve's NaN and -1 are not drawable: ignored.
      {"widens to powers of ten", {1, 2}, {250, 3}, {NAN, -1}, true, 1, 1000},
      {"an exact power gets one decade", {1}, {10}, {}, true, 10, 100},
      {"nothing drawable", {1}, {NAN}, {}, false, 0, 0},
  };
  for (const auto& k : cases) {
    SCOPED_TRACE(k.name);
    Curve c;
    c.cycle = k.cycle;
    c.train_rms_pct = k.train_rms_pct;
    c.test_rms_pct = k.test_rms_pct;
    double lo = 0, hi = 0;
    ASSERT_EQ(LogRange({&c}, &lo, &hi), k.drawable);
    if (!k.drawable) continue;
    EXPECT_DOUBLE_EQ(lo, k.lo);
    EXPECT_DOUBLE_EQ(hi, k.hi);
  }
}

TEST(TerminalChartTest, CornersAndLogMiddle) {
  // cycle 0 at 100% (top left), cycle 10 at 1% (bottom right), cycle 5 at
  // 10%: on a log axis from 1 to 100 that is the middle row.
  Curve c;
  c.cycle = {0, 5, 10};
  c.train_rms_pct = {100, 10, 1};
  TerminalChartOptions options;
  options.width = 11;
  options.height = 5;
  const std::vector<std::string> lines =
      absl::StrSplit(RenderTerminalChart(c, options), '\n');
  ASSERT_EQ(lines.size(), 5u + 3u + 1u);  // trailing newline
  const size_t plot = 11;                 // "%9s |" prefix
  EXPECT_EQ(lines[0].substr(plot), "*          ");
  EXPECT_EQ(lines[2].substr(plot), "     *     ");
  EXPECT_EQ(lines[4].substr(plot), "          *");
  EXPECT_THAT(lines[0], HasSubstr("100"));
  EXPECT_THAT(lines[4], HasSubstr("1 |"));
}

TEST(TerminalChartTest, TrainAndTestOverlapAsHash) {
  Curve c;
  c.cycle = {0, 4};
  c.train_rms_pct = {10, 1};
  c.test_rms_pct = {10, 5};
  TerminalChartOptions options;
  options.width = 10;
  options.height = 4;
  const std::string chart = RenderTerminalChart(c, options);
  const std::vector<std::string> lines = absl::StrSplit(chart, '\n');
  EXPECT_EQ(lines[0][11], '#');
  EXPECT_THAT(chart, HasSubstr("o"));
}

TEST(TerminalChartTest, EmptyCurveSaysSo) {
  EXPECT_THAT(RenderTerminalChart(Curve{}), HasSubstr("(no points yet)"));
}

TEST(LinearTicksTest, NiceSteps) {
  EXPECT_THAT(LinearTicks(30, 8), ElementsAre(0, 5, 10, 15, 20, 25, 30));
  EXPECT_THAT(LinearTicks(1000, 4), ElementsAre(0, 500, 1000));
  EXPECT_THAT(LinearTicks(7, 10), ElementsAre(0, 1, 2, 3, 4, 5, 6, 7));
}

TEST(CurvesSvgTest, OnePolylinePerSeriesWithTitles) {
  Curve a{"job-a", {1, 2, 3}, {50, 20, 10}, {60, 30, 15}};
  Curve b{"job-b", {1, 2}, {40, 4}, {NAN, NAN}};
  const std::string svg = RenderCurvesSvg({a, b});
  size_t count = 0;
  for (size_t p = svg.find("<polyline"); p != std::string::npos;
       p = svg.find("<polyline", p + 1)) {
    ++count;
  }
  EXPECT_EQ(count, 3u);  // b has no test points
  EXPECT_THAT(svg, HasSubstr("job-a train"));
  EXPECT_THAT(svg, HasSubstr("job-a test"));
  EXPECT_THAT(svg, HasSubstr("job-b train"));
  EXPECT_THAT(svg, ::testing::Not(HasSubstr("job-b test")));
}

TEST(DecimateTest, KeepsExtremesPerHalfPixel) {
  // Five points within x in [10, 10.5): first, min, max and last survive.
  const std::vector<Vec2> in = {{10.0, 5}, {10.1, 9}, {10.2, 1},
                                {10.3, 4}, {10.4, 6}, {11.0, 3}};
  const std::vector<Vec2> out = DecimateForDrawing(in);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out[0].y, 5);
  EXPECT_EQ(out[1].y, 9);  // the max comes before the min
  EXPECT_EQ(out[2].y, 1);
  EXPECT_EQ(out[3].y, 6);
  EXPECT_EQ(out[4].y, 3);
}

TEST(DecimateTest, BoundsTheSizeOfLongCurves) {
  std::vector<Vec2> in;
  for (int i = 0; i < 100000; ++i) {
    in.push_back({600.0 * i / 100000, (i % 7) * 1.0});
  }
  // 1200 half-pixel buckets, at most 4 points each.
  EXPECT_LE(DecimateForDrawing(in).size(), 4u * 1200u);
}

}  // namespace
}  // namespace roboemu::client

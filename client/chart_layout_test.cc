// The SVG charts' layout, measured by Python from the emitted coordinates
// and font sizes (0.6 em per character, ascent 0.8 em, descent 0.2 em): the
// documents parse, the title sits above the plot area clear of the y-axis
// title, which is turned upright left of its tick labels, and every legend
// entry is inside the picture, whole.
#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "client/curve_chart.h"
#include "client/model_flags.h"
#include "client/render_command.h"
#include "client/report_charts.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/cli_runner.h"
#include "tests/testing/temp_dir.h"

namespace roboemu::client {
namespace {

using ::testing::Contains;
using ::testing::IsSupersetOf;

// 60 characters.
constexpr char kLongLabel[] =
    "job-0123456789abcdef (en1 h40 per_sensor+cos_sin+relative L2)";

constexpr char kMeasure[] = R"py(
import math, re, sys, xml.etree.ElementTree as E
ns = '{http://www.w3.org/2000/svg}'
root = E.parse(sys.argv[1]).getroot()
assert root.tag == ns + 'svg', root.tag
vx, vy, vw, vh = [float(v) for v in root.get('viewBox').split()]
SHIFT = {'start': 0, 'middle': 0.5, 'end': 1}

def box(t):
    x, y = float(t.get('x')), float(t.get('y'))
    s = float(t.get('font-size'))
    w = 0.6 * s * len(t.text or '')
    left = x - w * SHIFT[t.get('text-anchor', 'start')]
    pts = [(left, y - 0.8 * s), (left + w, y - 0.8 * s),
           (left, y + 0.2 * s), (left + w, y + 0.2 * s)]
    m = re.fullmatch(r'rotate\((\S+) (\S+) (\S+)\)', t.get('transform', ''))
    if m:
        a = math.radians(float(m.group(1)))
        cx, cy = float(m.group(2)), float(m.group(3))
        c, n = math.cos(a), math.sin(a)
        pts = [(cx + (px - cx) * c - (py - cy) * n,
                cy + (px - cx) * n + (py - cy) * c) for px, py in pts]
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return min(xs), min(ys), max(xs), max(ys)

def overlap(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]

def inside(b):
    return vx <= b[0] and b[2] <= vx + vw and vy <= b[1] and b[3] <= vy + vh

texts = list(root.iter(ns + 'text'))
def of(c):
    return [t for t in texts if t.get('class') == c]
out = []
for t in texts:
    if not inside(box(t)):
        out.append('outside ' + (t.text or ''))
for t in of('legend-entry'):
    out.append('legend ' + t.text)
titles, ylabels = of('title'), of('y-label')
if titles and ylabels:
    title, ylabel = box(titles[0]), box(ylabels[0])
    ticks = of('tick')
    yticks = [box(t) for t in ticks if t.get('text-anchor') == 'end']
    frame = [e for e in root.iter(ns + 'polygon')
             if e.get('class') == 'axis'][0]
    top = min(float(p.split(',')[1]) for p in frame.get('points').split())
    turned = 'rotate(-90 ' in ylabels[0].get('transform', '')
    out += [
        'title and y label overlap: %s' % overlap(title, ylabel),
        'title above the plot: %s' % (title[3] <= top),
        'y label turned: %s' % turned,
        'y label left of its ticks: %s' %
        all(ylabel[2] < b[0] for b in yticks),
        'y label overlaps a tick: %s' %
        any(overlap(ylabel, box(t)) for t in ticks)]
lines = {e.get('class'): e for e in root.iter(ns + 'line')}
circles = {e.get('class'): e for e in root.iter(ns + 'circle')}
KEYS = ('stroke', 'stroke-width', 'stroke-dasharray', 'fill')
for drawn, group in (('model-beam', lines), ('emulator-beam', lines),
                     ('emulator-reading', circles)):
    if drawn in group:
        sample = group.get('legend-' + drawn)
        same = sample is not None and all(
            group[drawn].get(k) == sample.get(k) for k in KEYS)
        dashed = group[drawn].get('stroke-dasharray') is not None
        out.append('%s: legend sample alike: %s, dashed: %s' %
                   (drawn, same, dashed))
print('\n'.join(out))
)py";

// The lines kMeasure prints for `svg`.
std::vector<std::string> Measure(const std::string& svg) {
  roboemu::testing::TempDir dir;
  std::ofstream(dir.File("chart.svg")) << svg;
  std::ofstream(dir.File("measure.py")) << kMeasure;
  const roboemu::testing::CliResult run = roboemu::testing::RunProcess(
      {"/usr/bin/python3", dir.File("measure.py"), dir.File("chart.svg")});
  EXPECT_TRUE(run.exited && run.exit_code == 0) << run.Describe();
  return absl::StrSplit(run.out, '\n', absl::SkipEmpty());
}

// What every chart of the LogChart frame must measure.
const std::vector<std::string> kFrameLayout = {
    "title and y label overlap: False", "title above the plot: True",
    "y label turned: True", "y label left of its ticks: True",
    "y label overlaps a tick: False"};

TEST(ChartLayoutTest, CurvesChartKeepsTitleClearAndLongLegendWhole) {
  Curve a{kLongLabel, {1, 2, 3}, {50, 20, 10}, {60, 30, 15}};
  Curve b{"job-b", {1, 2}, {40, 4}, {45, 5}};
  const std::vector<std::string> m = Measure(RenderCurvesSvg({a, b}));
  EXPECT_THAT(m, IsSupersetOf(kFrameLayout));
  // Whole and inside the picture: no "outside" line at all.
  EXPECT_THAT(m, Contains(std::string("legend ") + kLongLabel));
  EXPECT_THAT(m, Contains("legend dashed: test"));
  for (const std::string& line : m) EXPECT_NE(line.rfind("outside", 0), 0u);
}

TEST(ChartLayoutTest, BandAndScatterChartsShareTheLayout) {
  BandSeries s{kLongLabel, {1, 2, 3}, {9, 5, 2}, {8, 4, 1}, {10, 6, 3}};
  const ChartLabels labels{"Figure 4.1: training rms_pct of the refinements",
                           "cycle", "training rms_pct (log scale)"};
  std::vector<std::string> m = Measure(RenderBandChart({s}, labels));
  EXPECT_THAT(m, IsSupersetOf(kFrameLayout));
  EXPECT_THAT(m, Contains(std::string("legend ") + kLongLabel));
  for (const std::string& line : m) EXPECT_NE(line.rfind("outside", 0), 0u);

  m = Measure(RenderScatterChart(
      {{1.5, 0.4, 0, "a"}, {3, 0.2, 1, "b"}}, {"adam seed", kLongLabel},
      {"sweep: test rms_pct vs training time", "training seconds",
       "test rms_pct (log scale)"}));
  EXPECT_THAT(m, IsSupersetOf(kFrameLayout));
  EXPECT_THAT(m, Contains(std::string("legend ") + kLongLabel));
  for (const std::string& line : m) EXPECT_NE(line.rfind("outside", 0), 0u);
}

TEST(ChartLayoutTest, ModelRenderLegendDrawsWhatTheBeamsLookLike) {
  ModelComparison c;
  c.model_id = "model-0123456789abcdef";
  c.environment = {"straight", {{{0.0, 1.0}, 0.5}}};
  c.pose = {1.5, 2, 0.3};
  c.model_readings.assign(34, 1.25);
  absl::StatusOr<std::string> svg = RenderModelComparison(c);
  ASSERT_TRUE(svg.ok()) << svg.status();
  const std::vector<std::string> m = Measure(*svg);
  EXPECT_THAT(
      m, IsSupersetOf({"model-beam: legend sample alike: True, dashed: False",
                       "emulator-beam: legend sample alike: True, dashed: True",
                       "emulator-reading: legend sample alike: True, dashed: "
                       "False",
                       // The words say the same.
                       "legend model model-0123456789abcdef: solid blue line "
                       "to its reading",
                       "legend analytical emulator: dashed red line, dot at "
                       "its reading"}));
  for (const std::string& line : m) EXPECT_NE(line.rfind("outside", 0), 0u);

  c.model_readings.pop_back();
  EXPECT_EQ(RenderModelComparison(c).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace roboemu::client

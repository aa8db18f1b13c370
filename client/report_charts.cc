#include "client/report_charts.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>

#include "absl/strings/str_format.h"
#include "client/plot_command.h"
#include "client/svg.h"
#include "core/geometry.h"

namespace roboemu::client {
namespace {

constexpr const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                    "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                    "#bcbd22", "#17becf"};
const char* Colour(size_t k) { return kColours[k % std::size(kColours)]; }

bool Drawable(double v) { return std::isfinite(v) && v > 0; }

// The frame of every chart: 900 x 560 world units (pixels), y up, the plot
// area [x0, x1] x [y0, y1].
class Frame {
 public:
  static constexpr double kWidth = 900, kHeight = 560;
  static constexpr double x0 = 90, x1 = 680, y0 = 60, y1 = 510;

  // values: every y to fit (positive ones count); xmax: the largest x.
  Frame(const std::vector<double>& values, double xmax)
      : svg_(0, 0, kWidth, kHeight, kWidth) {
    double lo = INFINITY, hi = 0;
    for (double v : values) {
      if (!Drawable(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (!(hi > 0)) lo = 1, hi = 100;
    llo_ = std::floor(std::log10(lo));
    lhi_ = std::ceil(std::log10(hi));
    if (lhi_ <= llo_) lhi_ = llo_ + 1;
    xticks_ = LinearTicks(xmax > 0 ? xmax : 1, 8);
    xmax_ = std::max(xmax, xticks_.back());
  }

  Vec2 Map(double x, double y) const {
    return Vec2{x0 + (x1 - x0) * x / xmax_,
                y0 + (y1 - y0) * (std::log10(y) - llo_) / (lhi_ - llo_)};
  }

  void DrawAxes(const ChartLabels& labels) {
    SvgStyle frame;
    frame.stroke = "#000000";
    frame.stroke_width = 1.2;
    frame.css_class = "axis";
    SvgStyle grid;
    grid.stroke = "#dddddd";
    grid.stroke_width = 0.8;
    grid.css_class = "grid";
    svg_.BeginGroup("axes");
    svg_.Polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, frame);
    for (double t : xticks_) {
      const double x = x0 + (x1 - x0) * t / xmax_;
      svg_.Line({x, y0}, {x, y1}, grid);
      const std::string label = absl::StrFormat("%g", t);
      svg_.Text({x - 4.0 * label.size(), y0 - 22}, label, 14);
    }
    for (int e = static_cast<int>(llo_); e <= static_cast<int>(lhi_); ++e) {
      for (int m = 1; m <= 9; ++m) {
        const double v = m * std::pow(10.0, e);
        if (std::log10(v) > lhi_ + 1e-12) break;
        const double y = Map(0, v).y;
        if (m == 1) {
          svg_.Line({x0, y}, {x1, y}, grid);
          svg_.Text({x0 - 70, y - 5}, absl::StrFormat("%g", v), 14);
        } else {
          svg_.Line({x0 - 3, y}, {x0, y}, frame);
        }
      }
    }
    svg_.Text({(x0 + x1) / 2 - 40, 8}, labels.x_axis, 15);
    svg_.Text({8, y1 + 22}, labels.y_axis, 15);
    svg_.Text({x0, kHeight - 25}, labels.title, 18);
    svg_.EndGroup();
  }

  void DrawLegend(const std::vector<std::string>& names) {
    svg_.BeginGroup("legend");
    for (size_t k = 0; k < names.size(); ++k) {
      const double y = y1 - 10 - 22.0 * k;
      SvgStyle line;
      line.stroke = Colour(k);
      line.stroke_width = 3;
      svg_.Line({x1 + 15, y}, {x1 + 45, y}, line);
      svg_.Text({x1 + 52, y - 5}, names[k], 13);
    }
    svg_.EndGroup();
  }

  SvgWriter& svg() { return svg_; }

 private:
  SvgWriter svg_;
  double llo_ = 0, lhi_ = 2, xmax_ = 1;
  std::vector<double> xticks_;
};

}  // namespace

std::string RenderBandChart(const std::vector<BandSeries>& series,
                            const ChartLabels& labels) {
  std::vector<double> values;
  double xmax = 0;
  for (const BandSeries& s : series) {
    values.insert(values.end(), s.lo.begin(), s.lo.end());
    values.insert(values.end(), s.hi.begin(), s.hi.end());
    values.insert(values.end(), s.median.begin(), s.median.end());
    for (double x : s.x) xmax = std::max(xmax, x);
  }
  Frame frame(values, xmax);
  frame.DrawAxes(labels);
  frame.svg().BeginGroup("series");
  std::vector<std::string> names;
  for (size_t k = 0; k < series.size(); ++k) {
    const BandSeries& s = series[k];
    names.push_back(s.label);
    std::vector<Vec2> upper, lower, median;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (i < s.lo.size() && i < s.hi.size() && Drawable(s.lo[i]) &&
          Drawable(s.hi[i])) {
        upper.push_back(frame.Map(s.x[i], s.hi[i]));
        lower.push_back(frame.Map(s.x[i], s.lo[i]));
      }
      if (i < s.median.size() && Drawable(s.median[i])) {
        median.push_back(frame.Map(s.x[i], s.median[i]));
      }
    }
    if (!upper.empty()) {
      std::vector<Vec2> band = upper;
      band.insert(band.end(), lower.rbegin(), lower.rend());
      SvgStyle fill;
      fill.stroke = "none";
      fill.fill = Colour(k);
      fill.opacity = 0.18;
      fill.css_class = "band";
      frame.svg().Polygon(band, fill, s.label + " min-max");
    }
    if (!median.empty()) {
      SvgStyle line;
      line.stroke = Colour(k);
      line.stroke_width = 1.8;
      line.css_class = "median";
      frame.svg().Polyline(median, line, s.label + " median");
    }
  }
  frame.svg().EndGroup();
  frame.DrawLegend(names);
  return frame.svg().ToString();
}

std::string RenderScatterChart(const std::vector<ScatterPoint>& points,
                               const std::vector<std::string>& groups,
                               const ChartLabels& labels) {
  std::vector<double> values;
  double xmax = 0;
  for (const ScatterPoint& p : points) {
    values.push_back(p.y);
    xmax = std::max(xmax, p.x);
  }
  Frame frame(values, xmax);
  frame.DrawAxes(labels);
  frame.svg().BeginGroup("points");
  for (const ScatterPoint& p : points) {
    if (!Drawable(p.y) || !std::isfinite(p.x) || p.x < 0) continue;
    SvgStyle dot;
    dot.stroke = "#000000";
    dot.stroke_width = 0.6;
    dot.fill = Colour(static_cast<size_t>(std::max(0, p.group)));
    dot.css_class = "point";
    frame.svg().Circle(frame.Map(p.x, p.y), 5, dot, p.title);
  }
  frame.svg().EndGroup();
  frame.DrawLegend(groups);
  return frame.svg().ToString();
}

}  // namespace roboemu::client

#include "client/log_chart.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include "absl/strings/str_format.h"

namespace roboemu::client {

const char* ChartColour(size_t k) {
  static constexpr const char* kColours[] = {
      "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
      "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return kColours[k % std::size(kColours)];
}

bool Drawable(double v) { return std::isfinite(v) && v > 0; }

std::vector<double> LinearTicks(double max, int target) {
  if (!(max > 0)) max = 1;
  const double raw = max / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * p;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (int i = 0; i * step <= max * (1 + 1e-12); ++i) ticks.push_back(i * step);
  return ticks;
}

LogChart::LogChart(const std::vector<double>& values, double xmax,
                   double width_px)
    : svg_(0, 0, kWidth, kHeight, width_px) {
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

Vec2 LogChart::Map(double x, double y) const {
  return Vec2{x0 + (x1 - x0) * x / xmax_,
              y0 + (y1 - y0) * (std::log10(y) - llo_) / (lhi_ - llo_)};
}

void LogChart::DrawAxes(const ChartLabels& labels) {
  SvgStyle frame;
  frame.stroke = "#000000";
  frame.stroke_width = 1.2;
  frame.css_class = "axis";
  SvgStyle grid;
  grid.stroke = "#dddddd";
  grid.stroke_width = 0.8;
  grid.css_class = "grid";
  SvgTextStyle tick;
  tick.css_class = "tick";
  svg_.BeginGroup("axes");
  svg_.Polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, frame);
  tick.anchor = "middle";
  for (double t : xticks_) {
    const double x = x0 + (x1 - x0) * t / xmax_;
    svg_.Line({x, y0}, {x, y1}, grid);
    svg_.Line({x, y0}, {x, y0 - 6}, frame);
    svg_.Text({x, y0 - 22}, absl::StrFormat("%g", t), kTickSize, tick);
  }
  // The y tick labels end 10 units left of the axis; the widest sets where
  // the y-axis title can go.
  tick.anchor = "end";
  double widest_tick = 0;
  for (int e = static_cast<int>(llo_); e <= static_cast<int>(lhi_); ++e) {
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, e);
      if (std::log10(v) > lhi_ + 1e-12) break;
      const double y = Map(0, v).y;
      if (m == 1) {
        const std::string label = absl::StrFormat("%g", v);
        svg_.Line({x0, y}, {x1, y}, grid);
        svg_.Line({x0 - 6, y}, {x0, y}, frame);
        svg_.Text({x0 - 10, y - 5}, label, kTickSize, tick);
        widest_tick =
            std::max(widest_tick, EstimateTextWidth(label, kTickSize));
      } else {
        svg_.Line({x0 - 3, y}, {x0, y}, frame);
      }
    }
  }
  SvgTextStyle axis_title;
  axis_title.anchor = "middle";
  axis_title.css_class = "x-label";
  svg_.Text({(x0 + x1) / 2, 12}, labels.x_axis, kAxisTitleSize, axis_title);
  // Turned a quarter counter-clockwise, its glyphs rise to the left of the
  // baseline: the baseline sits a descent's width short of the tick labels.
  axis_title.css_class = "y-label";
  axis_title.rotate_degrees = 90;
  const double baseline = std::max(
      kAxisTitleSize, x0 - 10 - widest_tick - 8 - 0.25 * kAxisTitleSize);
  svg_.Text({baseline, (y0 + y1) / 2}, labels.y_axis, kAxisTitleSize,
            axis_title);
  SvgTextStyle title;
  title.anchor = "middle";
  title.css_class = "title";
  svg_.Text({(x0 + x1) / 2, kHeight - 30}, labels.title, kTitleSize, title);
  svg_.EndGroup();
}

void LogChart::DrawLegend(const std::vector<std::string>& names,
                          const std::string& dashed_note) {
  constexpr double kTextX = x1 + 52;
  double widest = 0;
  for (const std::string& name : names) {
    widest = std::max(widest, EstimateTextWidth(name, kLegendSize));
  }
  widest = std::max(widest, EstimateTextWidth(dashed_note, kLegendSize));
  svg_.ExtendRight(kTextX + widest + 12);
  svg_.BeginGroup("legend");
  SvgTextStyle text_style;
  text_style.css_class = "legend-entry";
  auto entry = [&](size_t row, const SvgStyle& line, const std::string& text) {
    const double y = y1 - 10 - 22.0 * row;
    svg_.Line({x1 + 15, y}, {x1 + 45, y}, line);
    svg_.Text({kTextX, y - 5}, text, kLegendSize, text_style);
  };
  for (size_t k = 0; k < names.size(); ++k) {
    SvgStyle line;
    line.stroke = ChartColour(k);
    line.stroke_width = 3;
    entry(k, line, names[k]);
  }
  if (!dashed_note.empty()) {
    SvgStyle line;
    line.stroke = "#000000";
    line.stroke_width = 1.5;
    line.dash = "6 4";
    entry(names.size(), line, dashed_note);
  }
  svg_.EndGroup();
}

}  // namespace roboemu::client

#include "client/log_chart.h"

#include <algorithm>
#include <cmath>
#include <iterator>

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
  svg_.BeginGroup("axes");
  svg_.Polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, frame);
  for (double t : xticks_) {
    const double x = x0 + (x1 - x0) * t / xmax_;
    svg_.Line({x, y0}, {x, y1}, grid);
    svg_.Line({x, y0}, {x, y0 - 6}, frame);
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
        svg_.Line({x0 - 6, y}, {x0, y}, frame);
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

void LogChart::DrawLegend(const std::vector<std::string>& names,
                          const std::string& dashed_note) {
  svg_.BeginGroup("legend");
  auto entry = [this](size_t row, const SvgStyle& line,
                      const std::string& text) {
    const double y = y1 - 10 - 22.0 * row;
    svg_.Line({x1 + 15, y}, {x1 + 45, y}, line);
    svg_.Text({x1 + 52, y - 5}, text, 13);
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

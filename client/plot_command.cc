#include "client/plot_command.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/svg.h"

namespace roboemu::client {
namespace {

// Distinct colours (Tableau 10).
constexpr const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                    "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                    "#bcbd22", "#17becf"};

}  // namespace

std::vector<Vec2> DecimateForDrawing(const std::vector<Vec2>& points) {
  std::vector<Vec2> out;
  size_t i = 0;
  while (i < points.size()) {
    // One bucket: the points within the same half pixel of x.
    const double bucket = std::floor(points[i].x * 2);
    size_t lo = i, hi = i, end = i;
    while (end < points.size() && std::floor(points[end].x * 2) == bucket) {
      if (points[end].y < points[lo].y) lo = end;
      if (points[end].y > points[hi].y) hi = end;
      ++end;
    }
    // First, extremes in their order, last: the drawn line looks the same.
    for (size_t k : {i, std::min(lo, hi), std::max(lo, hi), end - 1}) {
      if (out.empty() || out.back().x != points[k].x ||
          out.back().y != points[k].y) {
        out.push_back(points[k]);
      }
    }
    i = end;
  }
  return out;
}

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

std::string RenderCurvesSvg(const std::vector<Curve>& curves,
                            const PlotOptions& options) {
  // World units are pixels here: the chart is 900 x 560 with y up.
  const double W = 900, H = 560;
  const double x0 = 90, x1 = 700, y0 = 60, y1 = 510;
  SvgWriter svg(0, 0, W, H, options.width_px);
  std::vector<const Curve*> ptrs;
  double max_cycle = 1;
  for (const Curve& c : curves) {
    ptrs.push_back(&c);
    for (double x : c.cycle) max_cycle = std::max(max_cycle, x);
  }
  double lo = 1, hi = 100;
  LogRange(ptrs, &lo, &hi);
  const std::vector<double> xticks = LinearTicks(max_cycle, 8);
  const double xmax = std::max(max_cycle, xticks.back());
  const double llo = std::log10(lo), lhi = std::log10(hi);
  auto map = [&](double cycle, double v) {
    return Vec2{x0 + (x1 - x0) * cycle / xmax,
                y0 + (y1 - y0) * (std::log10(v) - llo) / (lhi - llo)};
  };

  SvgStyle frame;
  frame.stroke = "#000000";
  frame.stroke_width = 1.2;
  frame.css_class = "axis";
  SvgStyle grid;
  grid.stroke = "#dddddd";
  grid.stroke_width = 0.8;
  grid.css_class = "grid";
  svg.BeginGroup("axes");
  svg.Polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, frame);
  for (double t : xticks) {
    const double x = x0 + (x1 - x0) * t / xmax;
    svg.Line({x, y0}, {x, y1}, grid);
    svg.Line({x, y0}, {x, y0 - 6}, frame);
    const std::string label = absl::StrFormat("%g", t);
    svg.Text({x - 4.0 * label.size(), y0 - 22}, label, 14);
  }
  for (int e = static_cast<int>(std::lround(llo));
       e <= static_cast<int>(std::lround(lhi)); ++e) {
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, e);
      if (v < lo * (1 - 1e-12) || v > hi * (1 + 1e-12)) continue;
      const double y = map(0, v).y;
      if (m == 1) {
        svg.Line({x0, y}, {x1, y}, grid);
        svg.Line({x0 - 6, y}, {x0, y}, frame);
        svg.Text({x0 - 70, y - 5}, absl::StrFormat("%g", v), 14);
      } else {
        svg.Line({x0 - 3, y}, {x0, y}, frame);
      }
    }
  }
  svg.Text({(x0 + x1) / 2 - 20, 8}, "cycle", 15);
  svg.Text({8, y1 + 22}, "rms_pct (log scale)", 15);
  svg.Text({x0, H - 25}, options.title, 18);
  svg.EndGroup();

  svg.BeginGroup("curves");
  for (size_t k = 0; k < curves.size(); ++k) {
    const Curve& c = curves[k];
    const std::string colour = kColours[k % std::size(kColours)];
    for (int series = 0; series < (options.test_curves ? 2 : 1); ++series) {
      const std::vector<double>& ys =
          series == 0 ? c.train_rms_pct : c.test_rms_pct;
      std::vector<Vec2> points;
      for (size_t i = 0; i < ys.size() && i < c.cycle.size(); ++i) {
        if (std::isfinite(ys[i]) && ys[i] > 0)
          points.push_back(map(c.cycle[i], ys[i]));
      }
      if (points.empty()) continue;
      points = DecimateForDrawing(points);
      SvgStyle line;
      line.stroke = colour;
      line.stroke_width = 1.6;
      line.css_class = "curve";
      if (series == 1) line.dash = "6 4";
      const std::string title =
          absl::StrCat(c.label, series == 0 ? " train" : " test");
      if (points.size() == 1) {
        SvgStyle dot = line;
        dot.fill = colour;
        svg.Circle(points[0], 2.5, dot, title);
      } else {
        svg.Polyline(points, line, title);
      }
    }
  }
  svg.EndGroup();

  svg.BeginGroup("legend");
  for (size_t k = 0; k < curves.size(); ++k) {
    const double y = y1 - 10 - 22.0 * k;
    SvgStyle line;
    line.stroke = kColours[k % std::size(kColours)];
    line.stroke_width = 2;
    svg.Line({x1 + 15, y}, {x1 + 45, y}, line);
    svg.Text({x1 + 52, y - 5}, curves[k].label, 13);
  }
  if (options.test_curves && !curves.empty()) {
    const double y = y1 - 10 - 22.0 * curves.size();
    SvgStyle line;
    line.stroke = "#000000";
    line.stroke_width = 1.5;
    line.dash = "6 4";
    svg.Line({x1 + 15, y}, {x1 + 45, y}, line);
    svg.Text({x1 + 52, y - 5}, "dashed: test", 13);
  }
  svg.EndGroup();
  return svg.ToString();
}

}  // namespace roboemu::client

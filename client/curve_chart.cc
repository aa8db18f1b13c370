#include "client/curve_chart.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "client/log_chart.h"
#include "client/svg.h"

namespace roboemu::client {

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

std::string RenderCurvesSvg(const std::vector<Curve>& curves,
                            const PlotOptions& options) {
  std::vector<double> values;
  std::vector<std::string> names;
  double max_cycle = 1;
  for (const Curve& c : curves) {
    for (double x : c.cycle) max_cycle = std::max(max_cycle, x);
    values.insert(values.end(), c.train_rms_pct.begin(), c.train_rms_pct.end());
    values.insert(values.end(), c.test_rms_pct.begin(), c.test_rms_pct.end());
    names.push_back(c.label);
  }
  LogChart chart(values, max_cycle, options.width_px);
  chart.DrawAxes({options.title, "cycle", "rms_pct (log scale)"});
  SvgWriter& svg = chart.svg();
  svg.BeginGroup("curves");
  for (size_t k = 0; k < curves.size(); ++k) {
    const Curve& c = curves[k];
    for (int series = 0; series < (options.test_curves ? 2 : 1); ++series) {
      const std::vector<double>& ys =
          series == 0 ? c.train_rms_pct : c.test_rms_pct;
      std::vector<Vec2> points;
      for (size_t i = 0; i < ys.size() && i < c.cycle.size(); ++i) {
        if (Drawable(ys[i])) points.push_back(chart.Map(c.cycle[i], ys[i]));
      }
      if (points.empty()) continue;
      points = DecimateForDrawing(points);
      SvgStyle line;
      line.stroke = ChartColour(k);
      line.stroke_width = 1.6;
      line.css_class = "curve";
      if (series == 1) line.dash = "6 4";
      const std::string title =
          absl::StrCat(c.label, series == 0 ? " train" : " test");
      if (points.size() == 1) {
        SvgStyle dot = line;
        dot.fill = line.stroke;
        svg.Circle(points[0], 2.5, dot, title);
      } else {
        svg.Polyline(points, line, title);
      }
    }
  }
  svg.EndGroup();
  chart.DrawLegend(
      names, options.test_curves && !curves.empty() ? "dashed: test" : "");
  return svg.ToString();
}

}  // namespace roboemu::client

#include "client/report_charts.h"

#include <algorithm>
#include <cmath>

#include "client/log_chart.h"
#include "client/svg.h"
#include "core/base/geometry.h"

namespace roboemu::client {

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
  LogChart frame(values, xmax);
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
      fill.fill = ChartColour(k);
      fill.opacity = 0.18;
      fill.css_class = "band";
      frame.svg().Polygon(band, fill, s.label + " min-max");
    }
    if (!median.empty()) {
      SvgStyle line;
      line.stroke = ChartColour(k);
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
  LogChart frame(values, xmax);
  frame.DrawAxes(labels);
  frame.svg().BeginGroup("points");
  for (const ScatterPoint& p : points) {
    if (!Drawable(p.y) || !std::isfinite(p.x) || p.x < 0) continue;
    SvgStyle dot;
    dot.stroke = "#000000";
    dot.stroke_width = 0.6;
    dot.fill = ChartColour(static_cast<size_t>(std::max(0, p.group)));
    dot.css_class = "point";
    frame.svg().Circle(frame.Map(p.x, p.y), 5, dot, p.title);
  }
  frame.svg().EndGroup();
  frame.DrawLegend(groups);
  return frame.svg().ToString();
}

}  // namespace roboemu::client

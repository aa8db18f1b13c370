// The frame shared by every SVG chart of the CLI (`plot`, the `reproduce`
// and `sweep` reports): 900 x 560 world units (wider when the legend needs
// it), linear x from 0, log10 y covering whole decades, grid, tick labels,
// the title above the plot area, the y-axis title turned upright left of
// its tick labels, and a legend right of the plot.
#ifndef ROBOEMU_CLIENT_LOG_CHART_H_
#define ROBOEMU_CLIENT_LOG_CHART_H_

#include <cstddef>
#include <string>
#include <vector>

#include "client/svg.h"
#include "core/base/geometry.h"

namespace roboemu::client {

struct ChartLabels {
  std::string title;
  std::string x_axis;
  std::string y_axis;
};

// The k-th of ten distinct colours (Tableau 10), cycling.
const char* ChartColour(size_t k);

// True for a value a log axis can show (finite and > 0).
bool Drawable(double v);

// Returns "nice" tick positions (1, 2 or 5 times a power of ten apart)
// covering [0, max], at most about `target` of them, starting at 0.
std::vector<double> LinearTicks(double max, int target);

// Not thread-safe.
class LogChart {
 public:
  static constexpr double kWidth = 900, kHeight = 560;
  // The plot area [x0, x1] x [y0, y1] (y up).
  static constexpr double x0 = 100, x1 = 680, y0 = 60, y1 = 500;
  // Font sizes (world units) of the title, the axis titles, the tick
  // labels and the legend entries.
  static constexpr double kTitleSize = 18, kAxisTitleSize = 15, kTickSize = 14,
                          kLegendSize = 13;

  // values: every y to fit (the drawable ones count; none: 1 to 100);
  // xmax: the largest x. width_px: the rendered width.
  LogChart(const std::vector<double>& values, double xmax,
           double width_px = kWidth);

  // World position of (x, y); y must be drawable.
  Vec2 Map(double x, double y) const;
  // Frame, grid and ticks; the texts carry the classes "title", "x-label",
  // "y-label" and "tick".
  void DrawAxes(const ChartLabels& labels);
  // One coloured line per name (ChartColour order); a non-empty
  // `dashed_note` adds a dashed black entry with that text. Each text
  // (class "legend-entry") is written whole: the chart widens to fit the
  // longest.
  void DrawLegend(const std::vector<std::string>& names,
                  const std::string& dashed_note = "");

  SvgWriter& svg() { return svg_; }

 private:
  SvgWriter svg_;
  double llo_ = 0, lhi_ = 2, xmax_ = 1;  // log10 range, x range
  std::vector<double> xticks_;
};

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_LOG_CHART_H_

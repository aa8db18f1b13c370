// Several jobs' error curves on one log-scale SVG chart, in the manner of
// the seed's Figure 4.1 (rms_pct vs cycle): `roboemu plot` and the report's
// best-recipe curves.
#ifndef ROBOEMU_CLIENT_CURVE_CHART_H_
#define ROBOEMU_CLIENT_CURVE_CHART_H_

#include <string>
#include <vector>

#include "client/terminal_chart.h"
#include "core/base/geometry.h"

namespace roboemu::client {

struct PlotOptions {
  std::string title = "rms_pct vs cycle";
  double width_px = 900;
  // Also draw the test curves (dashed).
  bool test_curves = true;
};

// Returns the SVG document: axes with tick labels (x linear, y log10 with
// a tick per power of ten), one <polyline class="curve"> per curve and
// series (titled "LABEL train" / "LABEL test"), one colour per curve, and a
// legend. Works with empty curves (axes only).
std::string RenderCurvesSvg(const std::vector<Curve>& curves,
                            const PlotOptions& options = {});

// Thins a polyline (x in pixels, increasing) for drawing: within each half
// pixel of x keeps the first, lowest, highest and last points, so a curve of
// 100,000 cycles draws as it would in full with a few thousand points.
std::vector<Vec2> DecimateForDrawing(const std::vector<Vec2>& points);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_CURVE_CHART_H_

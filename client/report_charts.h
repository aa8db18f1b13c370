// SVG charts of the `reproduce` and `sweep` reports: median curves with a
// min-max band over seeds (the seed's Figure 4.1 with its spread), and a
// scatter of accuracy against training time. Log-scale y, linear x.
#ifndef ROBOEMU_CLIENT_REPORT_CHARTS_H_
#define ROBOEMU_CLIENT_REPORT_CHARTS_H_

#include <string>
#include <vector>

#include "client/log_chart.h"

namespace roboemu::client {

// One line of a band chart: x[i] with median[i] drawn as a line and
// [lo[i], hi[i]] as a shaded band. Non-positive or non-finite values are
// skipped.
struct BandSeries {
  std::string label;
  std::vector<double> x, median, lo, hi;
};

// One <polyline class="median"> and one <polygon class="band"> per series
// (each titled with the label), axes with tick labels, a legend.
std::string RenderBandChart(const std::vector<BandSeries>& series,
                            const ChartLabels& labels);

// One marker (<circle class="point">, titled) per point, coloured by group,
// with a legend of the group names.
struct ScatterPoint {
  double x = 0, y = 0;
  int group = 0;
  std::string title;
};
std::string RenderScatterChart(const std::vector<ScatterPoint>& points,
                               const std::vector<std::string>& groups,
                               const ChartLabels& labels);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_REPORT_CHARTS_H_

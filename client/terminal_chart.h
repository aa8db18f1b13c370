// Error curves (rms_pct vs cycle, docs/model.md §7) drawn as text for `roboemu
// watch`: a log-scale y axis, train as '*', test as 'o'.
#ifndef ROBOEMU_CLIENT_TERMINAL_CHART_H_
#define ROBOEMU_CLIENT_TERMINAL_CHART_H_

#include <string>
#include <vector>

namespace roboemu::client {

// One job's curve. Non-finite or non-positive values are not drawn (a NaN
// test rms_pct means "not evaluated").
struct Curve {
  std::string label;
  std::vector<double> cycle;
  std::vector<double> train_rms_pct;
  std::vector<double> test_rms_pct;
};

struct TerminalChartOptions {
  int width = 60;   // plot columns
  int height = 12;  // plot rows
};

// Returns `height` + 3 lines, each ending in '\n': the plot rows with the
// y labels (log scale), the x axis, its labels and a legend. An empty curve
// gives the axes with "(no points yet)".
std::string RenderTerminalChart(const Curve& curve,
                                const TerminalChartOptions& options = {});

// The y range covering every drawable value, widened to whole powers of
// ten when the values span less than one: [10^floor(log10 min),
// 10^ceil(log10 max)]. Returns false if nothing is drawable.
bool LogRange(const std::vector<const Curve*>& curves, double* lo, double* hi);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_TERMINAL_CHART_H_

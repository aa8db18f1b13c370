#include "client/terminal_chart.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/log_chart.h"

namespace roboemu::client {

bool LogRange(const std::vector<const Curve*>& curves, double* lo, double* hi) {
  double mn = HUGE_VAL, mx = -HUGE_VAL;
  for (const Curve* c : curves) {
    for (const std::vector<double>* ys :
         {&c->train_rms_pct, &c->test_rms_pct}) {
      for (double v : *ys) {
        if (!Drawable(v)) continue;
        mn = std::min(mn, v);
        mx = std::max(mx, v);
      }
    }
  }
  if (!(mn <= mx)) return false;
  *lo = std::pow(10.0, std::floor(std::log10(mn)));
  *hi = std::pow(10.0, std::ceil(std::log10(mx)));
  if (*hi <= *lo) *hi = *lo * 10;
  return true;
}

std::string RenderTerminalChart(const Curve& curve,
                                const TerminalChartOptions& options) {
  const int w = std::max(10, options.width);
  const int h = std::max(3, options.height);
  std::vector<std::string> grid(h, std::string(w, ' '));
  double lo = 1, hi = 10;
  const bool any = LogRange({&curve}, &lo, &hi);
  double max_cycle = 1;
  for (double c : curve.cycle) max_cycle = std::max(max_cycle, c);
  const double llo = std::log10(lo), lhi = std::log10(hi);
  auto plot = [&](const std::vector<double>& ys, char mark) {
    for (size_t i = 0; i < ys.size() && i < curve.cycle.size(); ++i) {
      if (!Drawable(ys[i])) continue;
      const int col = std::clamp(
          static_cast<int>(std::lround(curve.cycle[i] / max_cycle * (w - 1))),
          0, w - 1);
      const int row =
          std::clamp(static_cast<int>(std::lround((lhi - std::log10(ys[i])) /
                                                  (lhi - llo) * (h - 1))),
                     0, h - 1);
      char& cell = grid[row][col];
      cell = (cell == ' ' || cell == mark) ? mark : '#';
    }
  };
  plot(curve.train_rms_pct, '*');
  plot(curve.test_rms_pct, 'o');
  std::string out;
  for (int r = 0; r < h; ++r) {
    std::string label;
    if (r == 0 || r == h - 1 || r == h / 2) {
      const double v =
          std::pow(10.0, lhi - (lhi - llo) * r / static_cast<double>(h - 1));
      label = absl::StrFormat("%9.3g", v);
    }
    absl::StrAppendFormat(&out, "%9s |%s\n", label, grid[r]);
  }
  absl::StrAppend(&out, std::string(10, ' '), "+", std::string(w, '-'), "\n");
  const std::string right = absl::StrFormat("%.0f", max_cycle);
  absl::StrAppendFormat(
      &out, "%10s0%s%s cycle\n", "",
      std::string(std::max(1, w - 1 - static_cast<int>(right.size())), ' '),
      right);
  absl::StrAppend(&out, std::string(10, ' '),
                  any ? "* train rms_pct   o test rms_pct   # both (log y)"
                      : "(no points yet)",
                  "\n");
  return out;
}

}  // namespace roboemu::client

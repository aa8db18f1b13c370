#include "client/progress_lines.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "api/names.h"

namespace roboemu::client {

std::string Pct(double value, absl::string_view unit) {
  return std::isfinite(value) ? absl::StrFormat("%.4g%s", value, unit) : "-";
}

std::string ProgressLine(const v1::CurvePoint& p) {
  // A controller job's point: its cost and validation rates.
  if (p.cost() != 0) {
    return absl::StrFormat(
        "step %6d  cost %.4g  success %5.1f%%  collisions %5.1f%%  lr %.3g  "
        "%.1fs",
        p.cycle(), p.cost(), 100 * p.success_rate(), 100 * p.collision_rate(),
        p.learning_rate_hidden(), p.elapsed_seconds());
  }
  std::string line = absl::StrFormat(
      "cycle %6d  train %8s%%  test %8s%%  lr %.3g/%.3g  %.1fs", p.cycle(),
      Pct(p.train_rms_pct()), Pct(p.test_rms_pct()), p.learning_rate_hidden(),
      p.learning_rate_output(), p.elapsed_seconds());
  if (p.noise_applied()) absl::StrAppend(&line, "  noise");
  if (p.step_reversed()) absl::StrAppend(&line, "  reversed");
  return line;
}

std::string JobSummary(const v1::Job& job) {
  std::string s = absl::StrFormat(
      "job %s %s: %d cycles, train %s%%, test %s%%, %.1fs, stop %s", job.id(),
      api::JobStateName(job.state()), job.cycles(), Pct(job.train_rms_pct()),
      Pct(job.test_rms_pct()), job.elapsed_seconds(),
      api::StopReasonName(job.stop_reason()));
  if (!job.model_id().empty()) absl::StrAppend(&s, ", model ", job.model_id());
  if (!job.error().empty()) absl::StrAppend(&s, ", error: ", job.error());
  return s;
}

}  // namespace roboemu::client

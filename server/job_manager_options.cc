#include "server/job_manager_options.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/time.h"

namespace roboemu::server {

int64_t CeilDiv(int64_t a, int64_t b) { return a / b + (a % b != 0); }

int64_t CurvePoints(const TrainingOptions& options) {
  return CeilDiv(options.max_cycles, std::max(options.report_every, 1));
}

absl::Status CheckJobManagerOptions(const JobManager::Options& options) {
  if (options.max_running_jobs < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "max_running_jobs: must be >= 1, got ", options.max_running_jobs));
  }
  if (options.max_queued_jobs < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "max_queued_jobs: must be >= 0, got ", options.max_queued_jobs));
  }
  if (options.max_stored_jobs < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "max_stored_jobs: must be >= 1, got ", options.max_stored_jobs));
  }
  if (options.max_curve_points_per_job < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_curve_points_per_job: must be >= 1, got ",
                     options.max_curve_points_per_job));
  }
  if (options.curve_flush_points < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "curve_flush_points: must be >= 1, got ", options.curve_flush_points));
  }
  if (options.heartbeat <= absl::ZeroDuration() ||
      options.lease <= options.heartbeat) {
    return absl::InvalidArgumentError(
        absl::StrCat("lease: must be longer than heartbeat (",
                     absl::FormatDuration(options.heartbeat), "), got ",
                     absl::FormatDuration(options.lease)));
  }
  if (options.queue_poll <= absl::ZeroDuration()) {
    return absl::InvalidArgumentError(
        absl::StrCat("queue_poll: must be > 0, got ",
                     absl::FormatDuration(options.queue_poll)));
  }
  return absl::OkStatus();
}

absl::Status CheckJobLimits(const JobManager::Options& limits,
                            const TrainingOptions& options) {
  if (options.hidden_units > limits.max_hidden_units) {
    return absl::InvalidArgumentError(absl::StrCat(
        "options.hidden_units: must be <= ", limits.max_hidden_units,
        " (the server's max_hidden_units), got ", options.hidden_units));
  }
  for (const auto& [name, value] :
       {std::pair<const char*, int>{"training_patterns",
                                    options.training_patterns},
        std::pair<const char*, int>{"test_patterns", options.test_patterns}}) {
    if (value > limits.max_patterns_per_set) {
      return absl::InvalidArgumentError(absl::StrCat(
          "options.", name, ": must be <= ", limits.max_patterns_per_set,
          " (the server's max_patterns_per_set), got ", value));
    }
  }
  // Bounds the store's curve table: a client can't ask for a billion points.
  if (CurvePoints(options) > limits.max_curve_points_per_job) {
    const int64_t needed =
        CeilDiv(options.max_cycles, limits.max_curve_points_per_job);
    return absl::InvalidArgumentError(absl::StrCat(
        "options.report_every: max_cycles ", options.max_cycles,
        " / report_every ", options.report_every, " gives ",
        CurvePoints(options),
        " curve points, more than the server's "
        "max_curve_points_per_job (",
        limits.max_curve_points_per_job, "); use report_every >= ", needed,
        " or fewer max_cycles"));
  }
  return absl::OkStatus();
}

}  // namespace roboemu::server

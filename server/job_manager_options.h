// The checks of JobManager's options and of a job's options against them.
#ifndef ROBOEMU_SERVER_JOB_MANAGER_OPTIONS_H_
#define ROBOEMU_SERVER_JOB_MANAGER_OPTIONS_H_

#include <cstdint>

#include "absl/status/status.h"
#include "core/training/trainer.h"
#include "server/job_manager.h"

namespace roboemu::server {

// ceil(a / b) for a >= 0, b > 0; no overflow even when a is near INT64_MAX.
int64_t CeilDiv(int64_t a, int64_t b);

// Curve points a run of `options` reports: every report_every cycles and
// after the last.
int64_t CurvePoints(const TrainingOptions& options);

// InvalidArgument naming the first field of `options` out of its range.
absl::Status CheckJobManagerOptions(const JobManager::Options& options);

// InvalidArgument if a job's `options` exceed the limits of `limits`
// (max_hidden_units, max_patterns_per_set, max_curve_points_per_job),
// naming the field and the limit.
absl::Status CheckJobLimits(const JobManager::Options& limits,
                            const TrainingOptions& options);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_JOB_MANAGER_OPTIONS_H_

// `roboemu reproduce --controllers`: for both tasks of docs/model.md §10,
// controllers trained through the best emulators, through a weaker one
// (en1v10's sensors, follow_wall), through the analytical models, and the
// rule baseline, evaluated on the same fresh scenes; with each one's
// training time, its sensor emulator's test rms_pct and the error of that
// emulator's Jacobians against the analytical derivatives
// (core/emulator/jacobian_accuracy.h), which are what the controller
// learns from.
#ifndef ROBOEMU_CLIENT_REPRODUCE_CONTROLLERS_H_
#define ROBOEMU_CLIENT_REPRODUCE_CONTROLLERS_H_

#include <ostream>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "client/job_runner.h"
#include "core/emulator/jacobian_accuracy.h"

namespace roboemu::client {

struct ControllerReproduceOptions {
  // Time budget of each emulator job and each controller job (seconds).
  double emulator_seconds = 540;
  double controller_seconds = 600;
  // Fresh evaluation scenes per task and their seed.
  int scenes = 1000;
  uint64_t seed = 1;
  // Local evaluation threads.
  int threads = 1;
};

// One row of the comparison.
struct ControllerRow {
  std::string task;
  std::string controller;  // "through best_en1 + best_dyn1", "rule", ...
  double sensor_test_rms_pct = 0;  // NaN for analytical sensors and the rule
  // 100 x JacobianAccuracy::overall of the same emulator (NaN likewise).
  double sensor_jacobian_error_pct = 0;
  double train_seconds = 0;  // the controller job's (0 for the rule)
  double success_rate = 0;
  double collision_rate = 0;
  double mean_error = 0;
};

// 100 x the overall relative rms error of the Jacobians of the exported
// emulator `serialized` against the analytical model's.
absl::StatusOr<double> JacobianErrorPct(absl::string_view serialized,
                                        const JacobianAccuracyOptions& options);

// Trains the emulators and controllers on `runner` and evaluates them.
absl::StatusOr<std::vector<ControllerRow>> ReproduceControllers(
    JobRunner& runner, const ControllerReproduceOptions& options,
    std::ostream& progress);

// The rows as a Markdown document (controllers.md).
std::string ControllerReport(const ControllerReproduceOptions& options,
                             const std::vector<ControllerRow>& rows);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_REPRODUCE_CONTROLLERS_H_

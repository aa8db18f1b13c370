#include "client/reproduce_controllers.h"

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/evaluate_command.h"
#include "core/base/status_macros.h"
#include "core/controller/controller_model.h"
#include "core/controller/rule_controller.h"
#include "core/emulator/presets.h"
#include "core/emulator/trained_emulator.h"

namespace roboemu::client {
namespace {

// The evaluation scenes' seed differs from every job's.
constexpr uint64_t kSceneSeedOffset = 0x5eedc0de;

v1::StartJobRequest EmulatorJob(const std::string& preset, double seconds,
                                uint64_t seed) {
  v1::StartJobRequest request;
  request.set_preset(preset);
  request.set_display_name(absl::StrCat("reproduce controllers ", preset));
  v1::TrainingOptions* o = request.mutable_options();
  o->set_seed(seed);
  o->set_max_seconds(seconds);
  absl::StatusOr<Preset> p = FindPreset(preset);
  const int64_t cycles = p.ok() ? p->options.max_cycles : 10000;
  o->set_report_every(static_cast<int32_t>(std::max<int64_t>(1, cycles / 100)));
  return request;
}

// A controller job through `sensors` and `dynamics` (model ids or
// "analytical"), the task's recommended recipe within `seconds`.
v1::StartJobRequest ControllerJob(const std::string& task,
                                  const std::string& sensors,
                                  const std::string& dynamics, double seconds,
                                  uint64_t seed) {
  v1::StartJobRequest request;
  v1::ControllerJob* job = request.mutable_controller();
  job->set_task(task);
  job->set_sensors(sensors);
  job->set_dynamics(dynamics);
  job->set_max_seconds(seconds);
  job->set_seed(seed);
  request.set_display_name(absl::StrCat("reproduce controller ", task));
  return request;
}

// What a controller job was trained through.
struct Through {
  std::string label;
  std::string sensors_preset;   // empty: analytical
  std::string dynamics_preset;  // empty: analytical
};

// A percentage cell, "-" for NaN.
std::string PctCell(double pct) {
  return std::isnan(pct) ? std::string("-") : absl::StrFormat("%.3g %%", pct);
}

// For each task trained through two or more sensor emulators, how their
// errors compare and how their controllers did, best emulator first.
std::string EmulatorErrorComparison(const std::vector<ControllerRow>& rows) {
  std::string out;
  for (size_t a = 0; a < rows.size(); ++a) {
    if (std::isnan(rows[a].sensor_test_rms_pct)) continue;
    for (size_t b = a + 1; b < rows.size(); ++b) {
      const ControllerRow& best = rows[a];
      const ControllerRow& other = rows[b];
      if (other.task != best.task || std::isnan(other.sensor_test_rms_pct)) {
        continue;
      }
      absl::StrAppendFormat(
          &out,
          "\n%s: the sensor emulator of \"%s\" has %.3g times the test "
          "rms_pct (%.3g %% against %.3g %%) and %.3g times the Jacobian "
          "error (%.3g %% against %.3g %%) of \"%s\"; its controller "
          "succeeded on %.1f %% of the scenes against %.1f %%, with %.1f %% "
          "collisions against %.1f %%.\n",
          best.task, other.controller,
          other.sensor_test_rms_pct / best.sensor_test_rms_pct,
          other.sensor_test_rms_pct, best.sensor_test_rms_pct,
          other.sensor_jacobian_error_pct / best.sensor_jacobian_error_pct,
          other.sensor_jacobian_error_pct, best.sensor_jacobian_error_pct,
          best.controller, 100 * other.success_rate, 100 * best.success_rate,
          100 * other.collision_rate, 100 * best.collision_rate);
    }
  }
  return out;
}

}  // namespace

absl::StatusOr<double> JacobianErrorPct(
    absl::string_view serialized, const JacobianAccuracyOptions& options) {
  ASSIGN_OR_RETURN(std::shared_ptr<const TrainedEmulator> emulator,
                   TrainedEmulator::Parse(serialized));
  ASSIGN_OR_RETURN(const JacobianAccuracy accuracy,
                   MeasureJacobianAccuracy(*emulator, options));
  return 100 * accuracy.overall;
}

absl::StatusOr<std::vector<ControllerRow>> ReproduceControllers(
    JobRunner& runner, const ControllerReproduceOptions& o,
    std::ostream& progress) {
  progress << "== Emulators for the controllers\n";
  const std::vector<std::string> presets = {"best_en1", "best_en3", "best_dyn1",
                                            "en1v10"};
  std::vector<JobSpec> emulator_jobs;
  for (const std::string& preset : presets) {
    emulator_jobs.push_back(
        {preset, EmulatorJob(preset, o.emulator_seconds, o.seed)});
  }
  ASSIGN_OR_RETURN(std::vector<JobOutcome> emulators,
                   runner.Run(emulator_jobs, /*export_models=*/true, progress));
  std::map<std::string, JobOutcome> by_preset;
  std::map<std::string, double> jacobian_error_pct;
  for (size_t i = 0; i < presets.size(); ++i) {
    by_preset[presets[i]] = emulators[i];
    if (presets[i] == "best_dyn1") continue;  // only sensors are columns
    ASSIGN_OR_RETURN(
        jacobian_error_pct[presets[i]],
        JacobianErrorPct(emulators[i].serialized, JacobianAccuracyOptions()));
    progress << "[" << presets[i] << "] Jacobian error "
             << jacobian_error_pct[presets[i]] << "%\n"
             << std::flush;
  }

  const std::vector<std::pair<std::string, std::vector<Through>>> tasks = {
      {"follow_wall",
       {{"best_en1 + best_dyn1", "best_en1", "best_dyn1"},
        {"en1v10 + best_dyn1 (weaker)", "en1v10", "best_dyn1"},
        {"analytical", "", ""}}},
      {"pass",
       {{"best_en3 + best_dyn1", "best_en3", "best_dyn1"},
        {"analytical", "", ""}}}};
  std::vector<ControllerRow> rows;
  for (const auto& [task_name, throughs] : tasks) {
    progress << "== Controllers for " << task_name << "\n";
    std::vector<JobSpec> jobs;
    for (const Through& t : throughs) {
      auto id = [&](const std::string& preset) {
        return preset.empty() ? std::string("analytical")
                              : by_preset[preset].job.model_id();
      };
      jobs.push_back(
          {absl::StrCat(task_name, " through ", t.label),
           ControllerJob(task_name, id(t.sensors_preset), id(t.dynamics_preset),
                         o.controller_seconds, o.seed)});
    }
    ASSIGN_OR_RETURN(std::vector<JobOutcome> trained,
                     runner.Run(jobs, /*export_models=*/true, progress));
    ASSIGN_OR_RETURN(const Task task, NamedTask(task_name));
    std::vector<std::shared_ptr<const ControllerModel>> models;
    std::vector<std::pair<std::string, const SteeringPolicy*>> policies;
    for (size_t i = 0; i < trained.size(); ++i) {
      ASSIGN_OR_RETURN(std::shared_ptr<const ControllerModel> model,
                       ControllerModel::Parse(trained[i].serialized));
      models.push_back(model);
      policies.push_back({throughs[i].label, &models.back()->controller()});
    }
    ASSIGN_OR_RETURN(
        const RuleController rule,
        RuleController::Create(task.vehicle, task.dynamics.max_steer,
                               RuleControllerOptions()));
    policies.push_back({"rule baseline", &rule});
    progress << "evaluating on " << o.scenes << " fresh scenes\n";
    ASSIGN_OR_RETURN(const std::vector<EvaluatedPolicy> evaluated,
                     EvaluatePolicies(task, policies, o.scenes,
                                      o.seed + kSceneSeedOffset, o.threads));
    for (size_t i = 0; i < evaluated.size(); ++i) {
      ControllerRow row;
      row.task = task_name;
      row.controller = evaluated[i].name;
      row.sensor_test_rms_pct = row.sensor_jacobian_error_pct =
          std::numeric_limits<double>::quiet_NaN();
      if (i < trained.size()) {
        row.train_seconds = trained[i].job.elapsed_seconds();
        if (!throughs[i].sensors_preset.empty()) {
          const std::string& sensors = throughs[i].sensors_preset;
          row.sensor_test_rms_pct = by_preset[sensors].job.test_rms_pct();
          row.sensor_jacobian_error_pct = jacobian_error_pct[sensors];
        }
      }
      row.success_rate = evaluated[i].result.success_rate;
      row.collision_rate = evaluated[i].result.collision_rate;
      row.mean_error = evaluated[i].result.mean_error;
      rows.push_back(row);
    }
  }
  return rows;
}

std::string ControllerReport(const ControllerReproduceOptions& o,
                             const std::vector<ControllerRow>& rows) {
  std::string out = absl::StrFormat(
      "# Controllers trained through the emulators\n\n"
      "docs/model.md §10. Each controller is rolled out on the analytical "
      "models from the same %d fresh start scenes per task (seed %d) with "
      "the exact steering mapping. Emulator jobs had %g s each, controller "
      "jobs %g s each. The sensor Jacobian error is the relative rms error "
      "of the sensor emulator's Jacobians against the analytical model's "
      "derivatives on 1,000 test poses (core/emulator/jacobian_accuracy.h): "
      "the controller learns from those derivatives alone.\n\n"
      "| task | trained through | sensor test rms_pct | sensor Jacobian "
      "error | train s | success | collisions | task error |\n"
      "|---|---|---|---|---|---|---|---|\n",
      o.scenes, o.seed + kSceneSeedOffset, o.emulator_seconds,
      o.controller_seconds);
  for (const ControllerRow& r : rows) {
    absl::StrAppend(
        &out, absl::StrFormat(
                  "| %s | %s | %s | %s | %s | %.1f %% | %.1f %% | %.4g |\n",
                  r.task, r.controller, PctCell(r.sensor_test_rms_pct),
                  PctCell(r.sensor_jacobian_error_pct),
                  r.train_seconds > 0 ? absl::StrFormat("%.0f", r.train_seconds)
                                      : std::string("-"),
                  100 * r.success_rate, 100 * r.collision_rate, r.mean_error));
  }
  absl::StrAppend(&out, EmulatorErrorComparison(rows));
  return out;
}

}  // namespace roboemu::client

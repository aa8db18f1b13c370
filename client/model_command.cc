#include "client/model_command.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "api/names.h"
#include "client/command_error.h"
#include "client/json_output.h"
#include "client/model_fetch.h"
#include "client/progress_lines.h"
#include "client/stubs.h"
#include "core/emulator/jacobian_accuracy.h"
#include "google/protobuf/struct.pb.h"

namespace roboemu::client {
namespace {

std::string OutputName(const v1::Model& m, int i) {
  return i < m.output_names_size() ? m.output_names(i) : absl::StrCat(i);
}

// "12.345" for a relative error of 0.12345; "-" where nothing was compared.
std::string ErrorPct(double relative) {
  return std::isfinite(relative) ? absl::StrFormat("%.3f", 100 * relative)
                                 : "-";
}

std::string ModelText(const v1::Model& m, const JacobianAccuracy* jacobian) {
  std::string text = absl::StrCat(
      "id: ", m.id(), "\nname: ", m.display_name(), "\njob: ", m.job_id(),
      "\nkind: ", api::EmulatorKindName(m.kind()),
      "\nemulator: ", m.spec().name(), "\nenvironment: ", m.environment(),
      "\npreset: ", m.preset(), "\nshape: ", m.num_inputs(), "-",
      m.hidden_units(), "-", m.num_outputs(),
      "\ninputs: ", absl::StrJoin(m.input_names(), ","));
  // A controller has no rms_pct (docs/model.md §10 scores it by rollouts).
  if (m.kind() == v1::EMULATOR_KIND_CONTROLLER) {
    return absl::StrCat(text, "\ntask: ", m.task());
  }
  absl::StrAppend(
      &text, "\ntrain_rms_pct: ", Pct(m.train_rms_pct()),
      "\ntest_rms_pct: ", Pct(m.test_rms_pct()), "\ncycles: ", m.cycles(),
      "\nwall_seconds: ", absl::StrFormat("%.3f", m.wall_seconds()));
  if (jacobian != nullptr) {
    absl::StrAppend(&text,
                    "\njacobian_error_pct: ", ErrorPct(jacobian->overall), " (",
                    jacobian->compared, " derivatives compared, ",
                    jacobian->skipped, " next to a jump skipped)");
  }
  absl::StrAppend(&text, jacobian != nullptr
                             ? "\nper output: test rms_pct, jacobian error %"
                             : "\nper-output test rms_pct:");
  for (int i = 0; i < m.test_rms_pct_per_output_size(); ++i) {
    absl::StrAppendFormat(&text, "\n  %-8s %s", OutputName(m, i),
                          Pct(m.test_rms_pct_per_output(i)));
    if (jacobian != nullptr && i < jacobian->relative_rms_error.size()) {
      absl::StrAppend(&text, "  ", ErrorPct(jacobian->relative_rms_error(i)));
    }
  }
  return text;
}

// {"model": <the Model>, "jacobian": {"overall_pct", "compared", "skipped",
// "per_output_pct": {name: pct or null}}}.
std::string ModelJson(const v1::Model& m, const JacobianAccuracy& jacobian) {
  auto number_or_null = [](double relative) {
    google::protobuf::Value value;
    if (std::isfinite(relative)) {
      value.set_number_value(100 * relative);
    } else {
      value.set_null_value(google::protobuf::NULL_VALUE);
    }
    return value;
  };
  google::protobuf::Struct errors;
  auto& fields = *errors.mutable_fields();
  fields["overall_pct"] = number_or_null(jacobian.overall);
  fields["compared"].set_number_value(static_cast<double>(jacobian.compared));
  fields["skipped"].set_number_value(static_cast<double>(jacobian.skipped));
  auto& per_output =
      *fields["per_output_pct"].mutable_struct_value()->mutable_fields();
  for (Eigen::Index i = 0; i < jacobian.relative_rms_error.size(); ++i) {
    per_output[OutputName(m, static_cast<int>(i))] =
        number_or_null(jacobian.relative_rms_error(i));
  }
  return absl::StrCat("{\"model\":", ToJson(m),
                      ",\"jacobian\":", ToJson(errors), "}");
}

}  // namespace

void AddModelCommand(CLI::App* app, ModelOptions* options) {
  AddIdCommand(app, "model", "show a model (server)", "model id",
               &options->model);
  options->command = options->model.command;
  options->command->add_flag(
      "--jacobian", options->jacobian,
      "also the error of the emulator's derivatives against the analytical "
      "model's, per output (measured here)");
  options->command
      ->add_option("--jacobian-points", options->jacobian_points,
                   "poses the derivatives are compared at")
      ->check(CLI::Range(1, 1000000));
}

int RunModelCommand(const ModelOptions& options) {
  const RemoteFlags& flags = options.model.flags;
  absl::StatusOr<Stubs> stubs = OpenStubs(flags);
  if (!stubs.ok()) return FailServer(flags.json, stubs.status());
  const absl::StatusOr<v1::Model> model =
      GetModel(flags, *stubs, options.model.id);
  if (!model.ok()) return FailServer(flags.json, model.status());
  if (!options.jacobian) {
    return PrintReply(flags.json, *model, ModelText(*model, nullptr));
  }
  if (model->kind() == v1::EMULATOR_KIND_CONTROLLER) {
    return FailUsage(flags.json,
                     absl::InvalidArgumentError(absl::StrCat(
                         "--jacobian: model ", options.model.id,
                         " is a controller; it has no analytical model")));
  }
  absl::StatusOr<std::shared_ptr<const TrainedEmulator>> emulator =
      FetchEmulator(flags, options.model.id, "model");
  if (!emulator.ok()) return FailServer(flags.json, emulator.status());
  JacobianAccuracyOptions accuracy;
  accuracy.points = options.jacobian_points;
  absl::StatusOr<JacobianAccuracy> jacobian =
      MeasureJacobianAccuracy(**emulator, accuracy);
  if (!jacobian.ok()) return FailOffline(flags.json, jacobian.status());
  if (flags.json) {
    std::cout << ModelJson(*model, *jacobian) << "\n";
    return 0;
  }
  std::cout << ModelText(*model, &*jacobian) << "\n";
  return 0;
}

}  // namespace roboemu::client

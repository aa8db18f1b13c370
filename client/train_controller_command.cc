#include "client/train_controller_command.h"

#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/command_error.h"
#include "client/train_command.h"

namespace roboemu::client {
namespace {

// Parses "STEPS:K[:TEMPERATURE],..." into `job`'s stages.
absl::Status ParseStages(const std::string& text, v1::ControllerJob* job) {
  for (absl::string_view item : absl::StrSplit(text, ',')) {
    const std::vector<absl::string_view> parts = absl::StrSplit(item, ':');
    v1::ControllerStage stage;
    int steps = 0, k = 0;
    double temperature = 0;
    if (parts.size() < 2 || parts.size() > 3 ||
        !absl::SimpleAtoi(parts[0], &steps) ||
        !absl::SimpleAtoi(parts[1], &k) ||
        (parts.size() == 3 && !absl::SimpleAtod(parts[2], &temperature))) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--stages: must be STEPS:K[:TEMPERATURE],..., got \"", text, "\""));
    }
    stage.set_adam_steps(steps);
    stage.set_rollout_steps(k);
    stage.set_temperature(temperature);
    *job->add_stages() = stage;
  }
  return absl::OkStatus();
}

}  // namespace

void AddTrainControllerCommand(CLI::App* app, TrainControllerOptions* options) {
  v1::ControllerJob* j = options->request.mutable_controller();
  j->set_sensors("analytical");
  j->set_dynamics("analytical");
  CLI::App* t = AddRemoteCommand(
      app, "train-controller",
      "train a controller through sensor and dynamics models (server)",
      &options->flags);
  options->command = t;
  t->add_option_function<std::string>(
       "--task", [j](const std::string& v) { j->set_task(v); },
       "follow_wall|pass")
      ->required();
  t->add_option_function<std::string>(
      "--sensors", [j](const std::string& v) { j->set_sensors(v); },
      "sensors emulator model id, or analytical (default)");
  t->add_option_function<std::string>(
      "--dynamics", [j](const std::string& v) { j->set_dynamics(v); },
      "dynamics emulator model id, or analytical (default)");
  t->add_option_function<std::string>(
      "--name",
      [options](const std::string& v) { options->request.set_display_name(v); },
      "display name");
  t->add_option_function<int>(
      "--task-steps", [j](int v) { j->set_task_steps(v); },
      "steps K of the evaluated rollouts (default: the task's)");
  t->add_option_function<int>(
      "--hidden", [j](int v) { j->set_hidden_units(v); },
      "controller hidden units per layer");
  t->add_option_function<int>(
      "--layers", [j](int v) { j->set_hidden_layers(v); },
      "controller tanh hidden layers, 1-4");
  t->add_option("--stages", options->stages,
                "K schedule STEPS:K[:TEMPERATURE],... (default: the recipe's)");
  t->add_option_function<int>(
      "--scenes", [j](int v) { j->set_scenes_per_batch(v); },
      "start scenes per Adam step");
  t->add_option_function<int>(
      "--truncation", [j](int v) { j->set_truncation(v); },
      "truncated BPTT window in steps (0 = full)");
  t->add_option_function<double>(
      "--learning-rate", [j](double v) { j->set_learning_rate(v); },
      "Adam learning rate");
  t->add_option_function<double>(
      "--max-seconds", [j](double v) { j->set_max_seconds(v); },
      "wall-clock budget (0 = none)");
  t->add_option_function<uint64_t>(
      "--seed", [j](uint64_t v) { j->set_seed(v); }, "random seed");
  t->add_option_function<int>(
      "--report-every", [j](int v) { j->set_report_every(v); },
      "curve point (and validation) every this many steps");
  t->add_option_function<int>(
      "--validation-scenes", [j](int v) { j->set_validation_scenes(v); },
      "scenes of the fixed validation set");
  t->add_option_function<int64_t>(
      "--checkpoint-every", [j](int64_t v) { j->set_checkpoint_every(v); },
      "checkpoint every this many steps, for `resume` (0 = never)");
  t->add_flag("--watch", options->watch, "show progress until the job ends");
  t->add_flag("--wait", options->wait, "block until the job ends");
}

int RunTrainControllerCommand(const TrainControllerOptions& options) {
  v1::StartJobRequest request = options.request;
  if (!options.stages.empty()) {
    absl::Status parsed =
        ParseStages(options.stages, request.mutable_controller());
    if (!parsed.ok()) return FailUsage(options.flags.json, parsed);
  }
  return StartAndFollowJob(options.flags, request, options.watch, options.wait);
}

}  // namespace roboemu::client

#include "client/rollout_command.h"

#include <iostream>
#include <memory>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/command_error.h"
#include "client/controller_fetch.h"
#include "client/file_io.h"
#include "client/rollout_svg.h"
#include "core/controller/evaluation.h"

namespace roboemu::client {

void AddRolloutCommand(CLI::App* app, RolloutOptions* options) {
  CLI::App* c = AddRemoteCommand(
      app, "rollout",
      "draw closed-loop rollouts of a controller (server model, local "
      "rollouts on the analytical models)",
      &options->flags);
  options->command = c;
  AddControllerRunFlags(c, &options->model, &options->task, &options->scenes,
                        &options->seed, 1000);
  c->add_option("-o,--output", options->output, "SVG file ('-' = stdout)")
      ->required();
  c->add_flag("--animate", options->animate,
              "an animated picture (SVG animation) of the first scene");
}

int RunRolloutCommand(const RolloutOptions& options) {
  const bool json = options.flags.json;
  absl::StatusOr<std::shared_ptr<const ControllerModel>> model =
      FetchController(options.flags, options.model, "model");
  if (!model.ok()) return FailServer(json, model.status());
  absl::StatusOr<Task> task = ControllerRunTask(**model, options.task);
  if (!task.ok()) return FailUsage(json, task.status());
  const std::vector<Scene> starts =
      SampleStartScenes(*task, options.scenes, options.seed);
  absl::StatusOr<std::vector<Trajectory>> runs = RolloutOnModel(
      *task, (*model)->controller(), starts, EvaluationOptions(), nullptr);
  if (!runs.ok()) return FailServer(json, runs.status());
  const std::string svg = options.animate
                              ? AnimatedRolloutSvg(*task, runs->front())
                              : RolloutSvg(*task, *runs);
  if (absl::Status written = WriteOutput(options.output, svg); !written.ok()) {
    return FailServer(json, written);
  }
  if (options.output == "-") return 0;
  for (size_t s = 0; s < runs->size(); ++s) {
    const TaskOutcome o = ScoreTrajectory(*task, (*runs)[s]);
    std::cout << (json
                      ? absl::StrFormat(
                            "{\"scene\":%d,\"success\":%s,\"collided\":%s,"
                            "\"error\":%.17g}",
                            s, o.success ? "true" : "false",
                            o.collided ? "true" : "false", o.error)
                      : absl::StrFormat("scene %2d  %-7s  %-9s  error %.4g", s,
                                        o.success ? "success" : "failure",
                                        o.collided ? "collision" : "", o.error))
              << "\n";
  }
  return 0;
}

}  // namespace roboemu::client

#include "client/evaluate_command.h"

#include <iostream>
#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/command_error.h"
#include "client/controller_fetch.h"
#include "core/base/status_macros.h"
#include "core/base/thread_pool.h"
#include "core/controller/rule_controller.h"

namespace roboemu::client {

void AddEvaluateCommand(CLI::App* app, EvaluateOptions* options) {
  CLI::App* c = AddRemoteCommand(
      app, "evaluate",
      "success, collisions and task error of a controller, the analytical-"
      "trained one and the rule baseline (server model, local rollouts)",
      &options->flags);
  options->command = c;
  AddControllerRunFlags(c, &options->model, &options->task, &options->scenes,
                        &options->seed, 100000);
  c->add_option("--analytical", options->analytical_model,
                "the controller trained through the analytical models");
  c->add_option("--threads", options->threads, "local compute threads")
      ->check(CLI::Range(1, 256));
}

absl::StatusOr<std::vector<EvaluatedPolicy>> EvaluatePolicies(
    const Task& task,
    const std::vector<std::pair<std::string, const SteeringPolicy*>>& policies,
    int scenes, uint64_t seed, int threads) {
  const std::vector<Scene> starts = SampleStartScenes(task, scenes, seed);
  ThreadPool pool(threads);
  std::vector<EvaluatedPolicy> rows;
  for (const auto& [name, policy] : policies) {
    ASSIGN_OR_RETURN(
        EvaluationResult result,
        EvaluatePolicy(task, *policy, starts, EvaluationOptions(), &pool));
    rows.push_back({name, std::move(result)});
  }
  return rows;
}

std::string EvaluationTable(const Task& task, int scenes, uint64_t seed,
                            const std::vector<EvaluatedPolicy>& rows,
                            bool json) {
  std::string out;
  if (json) {
    absl::StrAppend(&out, "{\"task\":\"", task.name, "\",\"scenes\":", scenes,
                    ",\"seed\":", seed, ",\"policies\":[");
    for (size_t i = 0; i < rows.size(); ++i) {
      const EvaluationResult& r = rows[i].result;
      absl::StrAppend(
          &out, i ? "," : "",
          absl::StrFormat("{\"name\":\"%s\",\"success_rate\":%.17g,"
                          "\"collision_rate\":%.17g,\"mean_error\":%.17g}",
                          rows[i].name, r.success_rate, r.collision_rate,
                          r.mean_error));
    }
    absl::StrAppend(&out, "]}\n");
    return out;
  }
  absl::StrAppend(&out, "task ", task.name, ", ", scenes,
                  " fresh scenes, seed ", seed, "\n");
  absl::StrAppend(&out, absl::StrFormat("%-28s %9s %11s %11s\n", "controller",
                                        "success", "collisions", "task error"));
  for (const EvaluatedPolicy& row : rows) {
    absl::StrAppend(&out,
                    absl::StrFormat("%-28s %8.1f%% %10.1f%% %11.4g\n", row.name,
                                    100 * row.result.success_rate,
                                    100 * row.result.collision_rate,
                                    row.result.mean_error));
  }
  return out;
}

int RunEvaluateCommand(const EvaluateOptions& options) {
  const bool json = options.flags.json;
  absl::StatusOr<std::shared_ptr<const ControllerModel>> model =
      FetchController(options.flags, options.model, "model");
  if (!model.ok()) return FailServer(json, model.status());
  std::shared_ptr<const ControllerModel> analytical;
  if (!options.analytical_model.empty()) {
    absl::StatusOr<std::shared_ptr<const ControllerModel>> fetched =
        FetchController(options.flags, options.analytical_model,
                        "--analytical");
    if (!fetched.ok()) return FailServer(json, fetched.status());
    analytical = *std::move(fetched);
  }
  absl::StatusOr<Task> task = ControllerRunTask(**model, options.task);
  if (!task.ok()) return FailUsage(json, task.status());
  absl::StatusOr<RuleController> rule = RuleController::Create(
      task->vehicle, task->dynamics.max_steer, RuleControllerOptions());
  if (!rule.ok()) return FailServer(json, rule.status());
  std::vector<std::pair<std::string, const SteeringPolicy*>> policies = {
      {options.model, &(*model)->controller()}};
  if (analytical != nullptr) {
    policies.push_back({absl::StrCat(options.analytical_model, " (analytical)"),
                        &analytical->controller()});
  }
  policies.push_back({"rule baseline", &*rule});
  absl::StatusOr<std::vector<EvaluatedPolicy>> rows = EvaluatePolicies(
      *task, policies, options.scenes, options.seed, options.threads);
  if (!rows.ok()) return FailServer(json, rows.status());
  std::cout << EvaluationTable(*task, options.scenes, options.seed, *rows,
                               json);
  return 0;
}

}  // namespace roboemu::client

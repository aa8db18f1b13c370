// `roboemu evaluate MODEL`: a controller, the one trained through the
// analytical models (--analytical) and the rule baseline, side by side on
// the same fresh start scenes (docs/model.md §10).
#ifndef ROBOEMU_CLIENT_EVALUATE_COMMAND_H_
#define ROBOEMU_CLIENT_EVALUATE_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/connection.h"
#include "core/controller/evaluation.h"
#include "core/controller/steering_policy.h"
#include "core/controller/task.h"

namespace roboemu::client {

struct EvaluateOptions {
  RemoteFlags flags;
  std::string model;             // positional
  std::string analytical_model;  // --analytical MODEL
  std::string task;              // --task; empty: the model's
  int scenes = 1000;             // --scenes
  uint64_t seed = 1;             // --seed
  int threads = 1;               // --threads: local compute threads
  CLI::App* command = nullptr;   // set by AddEvaluateCommand
};

void AddEvaluateCommand(CLI::App* app, EvaluateOptions* options);

// One evaluated policy of the table.
struct EvaluatedPolicy {
  std::string name;
  EvaluationResult result;
};

// Evaluates each policy on `scenes` start scenes of `task` drawn from
// Rng(seed), rolled out on the analytical models with the exact mapping.
absl::StatusOr<std::vector<EvaluatedPolicy>> EvaluatePolicies(
    const Task& task,
    const std::vector<std::pair<std::string, const SteeringPolicy*>>& policies,
    int scenes, uint64_t seed, int threads);

// The table: one line per policy with success and collision percentages
// and the mean task error; with `json` one JSON object.
std::string EvaluationTable(const Task& task, int scenes, uint64_t seed,
                            const std::vector<EvaluatedPolicy>& rows,
                            bool json);

// Prints the table. Returns 2 for bad flags, 1 for a server error or a
// model that is no controller.
int RunEvaluateCommand(const EvaluateOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_EVALUATE_COMMAND_H_

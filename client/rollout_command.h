// `roboemu rollout MODEL -o runs.svg`: closed-loop rollouts of a stored
// controller on the analytical models, drawn (client/rollout_svg.h).
#ifndef ROBOEMU_CLIENT_ROLLOUT_COMMAND_H_
#define ROBOEMU_CLIENT_ROLLOUT_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>

#include "client/connection.h"

namespace roboemu::client {

struct RolloutOptions {
  RemoteFlags flags;
  std::string model;   // positional
  std::string task;    // --task; empty: the model's
  int scenes = 12;     // --scenes
  uint64_t seed = 1;   // --seed
  std::string output;  // -o, --output
  // --animate: the output is the animated picture of the first scene.
  bool animate = false;
  CLI::App* command = nullptr;  // set by AddRolloutCommand
};

void AddRolloutCommand(CLI::App* app, RolloutOptions* options);

// Writes the picture and prints one line per scene (success, collision,
// task error; JSON with --json). Returns 2 for bad flags, 1 for a server or
// file error.
int RunRolloutCommand(const RolloutOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_ROLLOUT_COMMAND_H_

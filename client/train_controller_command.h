// `roboemu train-controller`: a controller job (docs/model.md §10) through
// sensor and dynamics models or the analytical ones.
#ifndef ROBOEMU_CLIENT_TRAIN_CONTROLLER_COMMAND_H_
#define ROBOEMU_CLIENT_TRAIN_CONTROLLER_COMMAND_H_

#include <CLI/CLI.hpp>

#include "client/connection.h"
#include "roboemu/v1/trainer.pb.h"

namespace roboemu::client {

// Flag storage of `roboemu train-controller`; must outlive parsing and
// running.
struct TrainControllerOptions {
  RemoteFlags flags;
  // The request, filled by the flag callbacks.
  v1::StartJobRequest request;
  // --stages "STEPS:K,STEPS:K,...": the K schedule; empty: the recipe's.
  std::string stages;
  bool watch = false;
  bool wait = false;
  CLI::App* command = nullptr;  // set by AddTrainControllerCommand
};

// Registers `train-controller` (--task, --sensors, --dynamics, --hidden,
// --layers, --stages, --scenes, --truncation, --learning-rate,
// --max-seconds, --seed, --report-every, --validation-scenes,
// --checkpoint-every, --task-steps, --name, --watch, --wait) on `app`.
void AddTrainControllerCommand(CLI::App* app, TrainControllerOptions* options);

// Starts the job and follows it as `train` does. Returns 2 for a malformed
// --stages, 1 for a server error or a job that ends FAILED or INTERRUPTED.
int RunTrainControllerCommand(const TrainControllerOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_TRAIN_CONTROLLER_COMMAND_H_

// `roboemu model ID`: shows a model: its shape, errors per output and
// origin; with --jacobian also how well its derivatives match the
// analytical model's.
#ifndef ROBOEMU_CLIENT_MODEL_COMMAND_H_
#define ROBOEMU_CLIENT_MODEL_COMMAND_H_

#include <CLI/CLI.hpp>

#include "client/connection.h"

namespace roboemu::client {

// Flag storage of `roboemu model`; must outlive parsing and running.
struct ModelOptions {
  IdCommandOptions model;       // the remote flags and the model id
  bool jacobian = false;        // --jacobian
  int jacobian_points = 1000;   // --jacobian-points
  CLI::App* command = nullptr;  // set by AddModelCommand
};

// Registers `model ID` and its flags on `app`, bound to `options`.
void AddModelCommand(CLI::App* app, ModelOptions* options);

// Prints the model (JSON with --json). With --jacobian, an emulator's
// Jacobian error per output (core/emulator/jacobian_accuracy.h, measured
// here on the exported model); JSON then {"model": ..., "jacobian": ...}.
// Returns 0, or 1 for an error of the server (NOT_FOUND for an unknown id)
// or the connection; 2 for --jacobian on a controller.
int RunModelCommand(const ModelOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_MODEL_COMMAND_H_

// `roboemu model ID`: shows a model: its shape, errors per output and origin.
#ifndef ROBOEMU_CLIENT_MODEL_COMMAND_H_
#define ROBOEMU_CLIENT_MODEL_COMMAND_H_

#include <CLI/CLI.hpp>

#include "client/connection.h"

namespace roboemu::client {

using ModelOptions = IdCommandOptions;

// Registers `model ID` on `app`, bound to `options`.
void AddModelCommand(CLI::App* app, ModelOptions* options);

// Prints the model (JSON with --json). Returns 0, or 1 for an error of
// the server (NOT_FOUND for an unknown id) or the connection.
int RunModelCommand(const ModelOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_MODEL_COMMAND_H_

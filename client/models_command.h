// `roboemu models`: lists the server's trained and imported models.
#ifndef ROBOEMU_CLIENT_MODELS_COMMAND_H_
#define ROBOEMU_CLIENT_MODELS_COMMAND_H_

#include <CLI/CLI.hpp>

#include "client/connection.h"

namespace roboemu::client {

// Flag storage of `roboemu models`; must outlive parsing and running.
struct ModelsOptions {
  RemoteFlags flags;
  int limit = 50;               // --limit: at most this many
  CLI::App* command = nullptr;  // set by AddModelsCommand
};

// Registers `models` and its flags on `app`, bound to `options`.
void AddModelsCommand(CLI::App* app, ModelsOptions* options);

// Prints a table of the models (the ListModelsResponse with --json).
// Returns 0, or 1 for an error of the server or the connection.
int RunModelsCommand(const ModelsOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_MODELS_COMMAND_H_

// `roboemu import FILE`: adds a model to the server from exported text.
#ifndef ROBOEMU_CLIENT_IMPORT_COMMAND_H_
#define ROBOEMU_CLIENT_IMPORT_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>

#include "client/connection.h"

namespace roboemu::client {

// Flag storage of `roboemu import`; must outlive parsing and running.
struct ImportOptions {
  RemoteFlags flags;
  std::string file;             // the positional argument, - for stdin
  std::string name;             // --name: display name
  CLI::App* command = nullptr;  // set by AddImportCommand
};

// Registers `import FILE` and its flags on `app`, bound to `options`.
void AddImportCommand(CLI::App* app, ImportOptions* options);

// Prints the new model's id (the model with --json). Returns 0; 2 if the
// file cannot be read; 1 for an error of the server (INVALID_ARGUMENT for a
// malformed text) or the connection.
int RunImportCommand(const ImportOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_IMPORT_COMMAND_H_

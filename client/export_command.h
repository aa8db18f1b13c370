// `roboemu export ID`: writes a model's portable text (for `import`).
#ifndef ROBOEMU_CLIENT_EXPORT_COMMAND_H_
#define ROBOEMU_CLIENT_EXPORT_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>

#include "client/connection.h"

namespace roboemu::client {

// Flag storage of `roboemu export`; must outlive parsing and running.
struct ExportOptions : IdCommandOptions {
  std::string output = "-";  // --output: a file, - for stdout
};

// Registers `export ID` and its flags on `app`, bound to `options`.
void AddExportCommand(CLI::App* app, ExportOptions* options);

// Writes the text to --output; to a file, also says so (the model as JSON
// with --json). Returns 0; 2 if the output cannot be written; 1 for an
// error of the server or the connection.
int RunExportCommand(const ExportOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_EXPORT_COMMAND_H_

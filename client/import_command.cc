#include "client/import_command.h"

#include "client/command_error.h"
#include "client/file_io.h"
#include "client/json_output.h"
#include "client/stubs.h"

namespace roboemu::client {

void AddImportCommand(CLI::App* app, ImportOptions* options) {
  options->command =
      AddRemoteCommand(app, "import", "add a model from exported text (server)",
                       &options->flags);
  options->command->add_option("file", options->file, "file, - for stdin")
      ->required();
  options->command->add_option("--name", options->name, "display name");
}

int RunImportCommand(const ImportOptions& options) {
  absl::StatusOr<std::string> text = ReadInput(options.file);
  if (!text.ok()) return FailUsage(options.flags.json, text.status());
  v1::ImportModelRequest request;
  request.set_serialized(*std::move(text));
  request.set_display_name(options.name);
  const absl::StatusOr<v1::Model> model =
      ConnectAndCall(options.flags, &Stubs::emulators,
                     &v1::Emulators::Stub::ImportModel, request);
  if (!model.ok()) return FailServer(options.flags.json, model.status());
  return PrintReply(options.flags.json, *model, model->id());
}

}  // namespace roboemu::client

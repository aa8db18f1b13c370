#include "client/export_command.h"

#include "absl/strings/str_cat.h"
#include "client/command_error.h"
#include "client/file_io.h"
#include "client/json_output.h"
#include "client/stubs.h"

namespace roboemu::client {

void AddExportCommand(CLI::App* app, ExportOptions* options) {
  AddIdCommand(app, "export", "write a model's portable text (server)",
               "model id", options);
  options->command
      ->add_option("--output,-o", options->output, "file, - for stdout")
      ->capture_default_str();
}

int RunExportCommand(const ExportOptions& options) {
  v1::ExportModelRequest request;
  request.set_model_id(options.id);
  const absl::StatusOr<v1::ExportModelResponse> response =
      ConnectAndCall(options.flags, &Stubs::emulators,
                     &v1::Emulators::Stub::ExportModel, request);
  if (!response.ok()) return FailServer(options.flags.json, response.status());
  const absl::Status status =
      WriteOutput(options.output, response->serialized());
  if (!status.ok()) return FailUsage(options.flags.json, status);
  if (options.output == "-") return 0;
  return PrintReply(
      options.flags.json, response->model(),
      absl::StrCat("exported ", options.id, " to ", options.output));
}

}  // namespace roboemu::client

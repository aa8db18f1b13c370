#include "client/models_command.h"

#include <iostream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "api/names.h"
#include "client/command_error.h"
#include "client/json_output.h"
#include "client/progress_lines.h"
#include "client/stubs.h"

namespace roboemu::client {

void AddModelsCommand(CLI::App* app, ModelsOptions* options) {
  options->command =
      AddRemoteCommand(app, "models", "list models (server)", &options->flags);
  options->command->add_option("--limit", options->limit, "at most this many")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
}

int RunModelsCommand(const ModelsOptions& options) {
  v1::ListModelsRequest request;
  request.set_page_size(options.limit);
  const absl::StatusOr<v1::ListModelsResponse> response =
      ConnectAndCall(options.flags, &Stubs::emulators,
                     &v1::Emulators::Stub::ListModels, request);
  if (!response.ok()) return FailServer(options.flags.json, response.status());
  if (options.flags.json) return PrintReply(true, *response, "");
  std::cout << absl::StrFormat("%-24s %-10s %-9s %-11s %9s %9s %-10s %s\n",
                               "ID", "KIND", "ENV", "SHAPE", "TRAIN%", "TEST%",
                               "PRESET", "JOB");
  for (const v1::Model& m : response->models()) {
    // A controller has no rms_pct (docs/model.md §10 scores it by rollouts).
    const bool controller = m.kind() == v1::EMULATOR_KIND_CONTROLLER;
    std::cout << absl::StrFormat(
        "%-24s %-10s %-9s %-11s %9s %9s %-10s %s\n", m.id(),
        api::EmulatorKindName(m.kind()),
        m.environment().empty() ? "-" : m.environment(),
        absl::StrCat(m.num_inputs(), "-", m.hidden_units(), "-",
                     m.num_outputs()),
        controller ? "-" : Pct(m.train_rms_pct()),
        controller ? "-" : Pct(m.test_rms_pct()),
        m.preset().empty() ? "-" : m.preset(),
        m.job_id().empty() ? "-" : m.job_id());
  }
  return 0;
}

}  // namespace roboemu::client

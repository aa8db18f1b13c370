#include "client/id_commands.h"
#include "client/progress_lines.h"

namespace roboemu::client {

void AddStopCommand(CLI::App* app, IdCommandOptions* options) {
  AddIdCommand(app, "stop", "stop a job (server)", "job id", options);
}

int RunStopCommand(const IdCommandOptions& options) {
  return CallJobAndPrint(options, &v1::Trainer::Stub::StopJob, JobSummary);
}

}  // namespace roboemu::client

#include "client/command_error.h"
#include "client/id_commands.h"
#include "client/json_output.h"
#include "client/progress_lines.h"
#include "client/stubs.h"

namespace roboemu::client {

void AddStopCommand(CLI::App* app, IdCommandOptions* options) {
  AddIdCommand(app, "stop", "stop a job (server)", "job id", options);
}

int RunStopCommand(const IdCommandOptions& options) {
  v1::StopJobRequest request;
  request.set_job_id(options.id);
  const absl::StatusOr<v1::Job> job = ConnectAndCall(
      options.flags, &Stubs::trainer, &v1::Trainer::Stub::StopJob, request);
  if (!job.ok()) return FailServer(options.flags.json, job.status());
  return PrintReply(options.flags.json, *job, JobSummary(*job));
}

}  // namespace roboemu::client

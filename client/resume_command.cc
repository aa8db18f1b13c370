#include "absl/strings/str_cat.h"
#include "client/command_error.h"
#include "client/id_commands.h"
#include "client/json_output.h"
#include "client/progress_lines.h"
#include "client/stubs.h"

namespace roboemu::client {

void AddResumeCommand(CLI::App* app, IdCommandOptions* options) {
  AddIdCommand(app, "resume",
               "continue an INTERRUPTED job from its last checkpoint (server)",
               "job id", options);
}

int RunResumeCommand(const IdCommandOptions& options) {
  v1::ResumeJobRequest request;
  request.set_job_id(options.id);
  const absl::StatusOr<v1::Job> job = ConnectAndCall(
      options.flags, &Stubs::trainer, &v1::Trainer::Stub::ResumeJob, request);
  if (!job.ok()) return FailServer(options.flags.json, job.status());
  return PrintReply(options.flags.json, *job,
                    absl::StrCat("resumed ", JobSummary(*job)));
}

}  // namespace roboemu::client

#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "api/names.h"
#include "client/command_error.h"
#include "client/id_commands.h"
#include "client/json_output.h"
#include "client/progress_lines.h"
#include "client/stubs.h"

namespace roboemu::client {
namespace {

std::string JobText(const v1::Job& job) {
  std::string text = absl::StrCat(
      "id: ", job.id(), "\nname: ", job.display_name(),
      "\nstate: ", api::JobStateName(job.state()),
      "\npreset: ", job.request().preset(), "\ncycles: ", job.cycles(),
      "\ntrain_rms_pct: ", Pct(job.train_rms_pct()),
      "\ntest_rms_pct: ", Pct(job.test_rms_pct()),
      "\nelapsed_seconds: ", absl::StrFormat("%.3f", job.elapsed_seconds()),
      "\nstop_reason: ", api::StopReasonName(job.stop_reason()),
      "\nmodel: ", job.model_id());
  if (!job.error().empty()) absl::StrAppend(&text, "\nerror: ", job.error());
  return text;
}

}  // namespace

void AddJobCommand(CLI::App* app, IdCommandOptions* options) {
  AddIdCommand(app, "job", "show a job (server)", "job id", options);
}

int RunJobCommand(const IdCommandOptions& options) {
  v1::GetJobRequest request;
  request.set_job_id(options.id);
  const absl::StatusOr<v1::Job> job = ConnectAndCall(
      options.flags, &Stubs::trainer, &v1::Trainer::Stub::GetJob, request);
  if (!job.ok()) return FailServer(options.flags.json, job.status());
  return PrintReply(options.flags.json, *job, JobText(*job));
}

}  // namespace roboemu::client

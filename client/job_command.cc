#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "api/names.h"
#include "client/id_commands.h"
#include "client/progress_lines.h"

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
  return CallJobAndPrint(options, &v1::Trainer::Stub::GetJob, JobText);
}

}  // namespace roboemu::client

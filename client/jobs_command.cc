#include "client/jobs_command.h"

#include <iostream>

#include "absl/strings/str_format.h"
#include "api/names.h"
#include "client/command_error.h"
#include "client/json_output.h"
#include "client/progress_lines.h"
#include "client/stubs.h"

namespace roboemu::client {

void AddJobsCommand(CLI::App* app, JobsOptions* options) {
  options->command = AddRemoteCommand(
      app, "jobs", "list training jobs (server)", &options->flags);
  options->command
      ->add_option("--state", options->state, "only jobs in this state")
      ->check(CLI::IsMember({"queued", "running", "succeeded", "stopped",
                             "failed", "interrupted"}));
  options->command->add_option("--limit", options->limit, "at most this many")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
}

int RunJobsCommand(const JobsOptions& options) {
  v1::ListJobsRequest request;
  if (!options.state.empty()) {
    absl::StatusOr<v1::JobState> state = api::JobStateFromName(options.state);
    if (!state.ok()) return FailUsage(options.flags.json, state.status());
    request.set_state(*state);
  }
  request.set_page_size(options.limit);
  const absl::StatusOr<v1::ListJobsResponse> response = ConnectAndCall(
      options.flags, &Stubs::trainer, &v1::Trainer::Stub::ListJobs, request);
  if (!response.ok()) return FailServer(options.flags.json, response.status());
  if (options.flags.json) return PrintReply(true, *response, "");
  std::cout << absl::StrFormat("%-24s %-11s %7s %9s %9s %-24s %s\n", "ID",
                               "STATE", "CYCLES", "TRAIN%", "TEST%", "MODEL",
                               "PRESET");
  for (const v1::Job& j : response->jobs()) {
    std::cout << absl::StrFormat(
        "%-24s %-11s %7d %9s %9s %-24s %s\n", j.id(),
        api::JobStateName(j.state()), j.cycles(), Pct(j.train_rms_pct()),
        Pct(j.test_rms_pct()), j.model_id().empty() ? "-" : j.model_id(),
        j.request().preset().empty() ? "-" : j.request().preset());
  }
  return 0;
}

}  // namespace roboemu::client

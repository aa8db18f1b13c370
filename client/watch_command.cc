#include "client/command_error.h"
#include "client/id_commands.h"
#include "client/job_follower.h"
#include "client/stubs.h"

namespace roboemu::client {

void AddWatchCommand(CLI::App* app, IdCommandOptions* options) {
  AddIdCommand(app, "watch", "follow a job's progress (server)", "job id",
               options);
}

int RunWatchCommand(const IdCommandOptions& options) {
  absl::StatusOr<Stubs> stubs = OpenStubs(options.flags);
  if (!stubs.ok()) return FailServer(options.flags.json, stubs.status());
  WatchPrinter printer(
      WatchPrinter::ToStdout(InteractiveMode(options.flags.json)));
  const absl::StatusOr<v1::Job> job = FollowJob(*stubs, options.id, &printer);
  return job.ok() ? 0 : FailServer(options.flags.json, job.status());
}

}  // namespace roboemu::client

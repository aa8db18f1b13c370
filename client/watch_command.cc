#include "client/watch_command.h"

#include <iostream>

#include "client/command_error.h"
#include "client/job_follower.h"
#include "client/json_output.h"
#include "client/stubs.h"

namespace roboemu::client {

void AddWatchCommand(CLI::App* app, WatchOptions* options) {
  AddIdCommand(app, "watch", "follow a job's progress (server)", "job id",
               options);
}

int RunWatchCommand(const WatchOptions& options) {
  absl::StatusOr<Stubs> stubs = OpenStubs(options.flags);
  if (!stubs.ok()) return FailServer(stubs.status());
  Curve curve;
  std::ostream& progress = options.flags.json ? std::cerr : std::cout;
  const absl::StatusOr<v1::Job> job =
      FollowJob(*stubs, options.id, InteractiveMode(options.flags.json),
                progress, &curve);
  if (!job.ok()) return FailServer(job.status());
  if (options.flags.json) return PrintReply(true, *job, "");
  return 0;
}

}  // namespace roboemu::client

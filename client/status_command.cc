#include "client/status_command.h"

#include <cstdint>
#include <iostream>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/time/time.h"
#include "client/command_error.h"
#include "client/human_units.h"
#include "client/json_output.h"
#include "client/stubs.h"

namespace roboemu::client {
std::string FormatServerStatus(const v1::ServerStatusResponse& s) {
  const absl::Time start = absl::FromUnixSeconds(s.start_time().seconds());
  std::string out;
  absl::StrAppendFormat(&out, "%-8s %s\n", "version", s.version());
  absl::StrAppendFormat(
      &out, "%-8s %s (since %s)\n", "uptime", HumanDuration(s.uptime_seconds()),
      absl::FormatTime("%Y-%m-%dT%H:%M:%SZ", start, absl::UTCTimeZone()));
  absl::StrAppendFormat(&out, "%-8s %d threads, %.1f%% busy over the last %s\n",
                        "pool", s.pool_threads(), 100.0 * s.pool_utilization(),
                        HumanDuration(s.utilization_window_seconds()));
  absl::StrAppendFormat(&out, "%-8s %d running (max %d), %d queued (max %d)\n",
                        "jobs", s.running_jobs(), s.max_running_jobs(),
                        s.queued_jobs(), s.max_queued_jobs());
  absl::StrAppendFormat(&out, "%-8s %.4g cycles/s\n", "speed",
                        s.cycles_per_second());
  absl::StrAppendFormat(&out, "%-8s %d jobs (max %d), %d models, %s\n", "store",
                        s.stored_jobs(), s.max_stored_jobs(), s.stored_models(),
                        HumanBytes(s.store_bytes()));
  absl::StrAppendFormat(&out, "%-8s %s\n", "replica", s.replica_id());
  absl::StrAppendFormat(&out, "%-8s %d alive (%s), %d running, %d queued\n",
                        "cluster", s.alive_replicas_size(),
                        absl::StrJoin(s.alive_replicas(), ", "),
                        s.cluster_running_jobs(), s.cluster_queued_jobs());
  return out;
}

void AddStatusCommand(CLI::App* app, StatusOptions* options) {
  options->command = AddRemoteCommand(
      app, "status", "the server's version, uptime, load and store (server)",
      &options->flags);
}

int RunStatusCommand(const StatusOptions& options) {
  const absl::StatusOr<v1::ServerStatusResponse> response = ConnectAndCall(
      options.flags, &Stubs::trainer, &v1::Trainer::Stub::ServerStatus,
      v1::ServerStatusRequest());
  if (!response.ok()) return FailServer(options.flags.json, response.status());
  if (options.flags.json) return PrintReply(true, *response, "");
  std::cout << FormatServerStatus(*response);
  return 0;
}

}  // namespace roboemu::client

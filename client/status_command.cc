#include "client/status_command.h"

#include <cstdint>
#include <iostream>

#include "absl/strings/str_format.h"
#include "absl/time/time.h"
#include "client/command_error.h"
#include "client/json_output.h"
#include "client/stubs.h"

namespace roboemu::client {
namespace {

// "1h02m03s", "4m05s", "7.2s".
std::string Duration(double seconds) {
  if (seconds < 60) return absl::StrFormat("%.1fs", seconds);
  const int64_t total = static_cast<int64_t>(seconds);
  if (total < 3600) {
    return absl::StrFormat("%dm%02ds", total / 60, total % 60);
  }
  return absl::StrFormat("%dh%02dm%02ds", total / 3600, total / 60 % 60,
                         total % 60);
}

// "512 B", "1.5 KiB", "12.0 MiB".
std::string Bytes(int64_t bytes) {
  if (bytes < 1024) return absl::StrFormat("%d B", bytes);
  double value = static_cast<double>(bytes);
  const char* unit = "B";
  for (const char* next : {"KiB", "MiB", "GiB", "TiB"}) {
    if (value < 1024) break;
    value /= 1024;
    unit = next;
  }
  return absl::StrFormat("%.1f %s", value, unit);
}

}  // namespace

std::string FormatServerStatus(const v1::ServerStatusResponse& s) {
  const absl::Time start = absl::FromUnixSeconds(s.start_time().seconds());
  std::string out;
  absl::StrAppendFormat(&out, "%-8s %s\n", "version", s.version());
  absl::StrAppendFormat(
      &out, "%-8s %s (since %s)\n", "uptime", Duration(s.uptime_seconds()),
      absl::FormatTime("%Y-%m-%dT%H:%M:%SZ", start, absl::UTCTimeZone()));
  absl::StrAppendFormat(&out, "%-8s %d threads, %.1f%% busy over the last %s\n",
                        "pool", s.pool_threads(), 100.0 * s.pool_utilization(),
                        Duration(s.utilization_window_seconds()));
  absl::StrAppendFormat(&out, "%-8s %d running (max %d), %d queued (max %d)\n",
                        "jobs", s.running_jobs(), s.max_running_jobs(),
                        s.queued_jobs(), s.max_queued_jobs());
  absl::StrAppendFormat(&out, "%-8s %.4g cycles/s\n", "speed",
                        s.cycles_per_second());
  absl::StrAppendFormat(&out, "%-8s %d jobs (max %d), %d models, %s\n", "store",
                        s.stored_jobs(), s.max_stored_jobs(), s.stored_models(),
                        Bytes(s.store_bytes()));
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

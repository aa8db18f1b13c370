#include "server/job_log_lines.h"

#include "absl/strings/ascii.h"
#include "api/names.h"
#include "server/log.h"

namespace roboemu::server {

std::string StateWord(v1::JobState state) {
  return absl::AsciiStrToUpper(api::JobStateName(state));
}

void LogFinished(const JobRecord& job) {
  if (job.state == v1::JOB_STATE_FAILED) {
    LogLine("job_failed")
        .Add("job", job.id)
        .Add("cycles", job.cycles)
        .Add("error", job.error)
        .Emit();
    return;
  }
  LogLine line("job_finished");
  line.Add("job", job.id)
      .Add("state", StateWord(job.state))
      .Add("cycles", job.cycles)
      .Add("rms_pct", job.train_rms_pct)
      .Add("test_rms_pct", job.test_rms_pct)
      .Add("seconds", job.elapsed_seconds);
  if (!job.model_id.empty()) line.Add("model", job.model_id);
  if (!job.error.empty()) line.Add("reason", job.error);
  line.Emit();
}

void LogStoreError(absl::string_view job_id, const absl::Status& status) {
  LogLine("store_error")
      .Add("job", job_id)
      .Add("error", status.ToString())
      .Emit();
}

}  // namespace roboemu::server

// The job manager's structured stderr lines (server/log.h) about jobs.
#ifndef ROBOEMU_SERVER_JOB_LOG_LINES_H_
#define ROBOEMU_SERVER_JOB_LOG_LINES_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "roboemu/v1/trainer.pb.h"
#include "server/job_store.h"

namespace roboemu::server {

// The state as log lines and error messages spell it ("RUNNING").
std::string StateWord(v1::JobState state);

// One "job_finished" line (or "job_failed" for FAILED) with the figures.
void LogFinished(const JobRecord& job);

// One "store_error" line: a store call for `job_id` (may be empty) failed.
void LogStoreError(absl::string_view job_id, const absl::Status& status);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_JOB_LOG_LINES_H_

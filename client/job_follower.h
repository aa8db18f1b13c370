// Follows a job's curve over WatchJob until its final message, printing
// progress as the points arrive (train --watch, watch, plot).
#ifndef ROBOEMU_CLIENT_JOB_FOLLOWER_H_
#define ROBOEMU_CLIENT_JOB_FOLLOWER_H_

#include <ostream>
#include <string>

#include "absl/status/statusor.h"
#include "client/stubs.h"
#include "client/terminal_chart.h"
#include "roboemu/v1/trainer.pb.h"

namespace roboemu::client {

// kSilent prints nothing; kPlain prints lines (for logs and pipes); kLive
// redraws a progress line and the chart in place (a terminal).
enum class WatchMode { kSilent, kPlain, kLive };

// kLive when stdout is a terminal and not `json`, else kPlain.
WatchMode InteractiveMode(bool json);

// Follows job `id` until its final message, appending every point to
// `curve`, and returns the job in its final state. kLive redraws a progress
// line and the chart on `out` (ANSI cursor-up + clear) at most ten times a
// second; kPlain prints a progress line for the first point and then at
// most one every half second, the last point's, and the chart and summary
// at the end. No deadline: a watch lasts as long as the job. Errors: the
// watch's status (NOT_FOUND for an unknown id), Unavailable when the stream
// ends without the final job.
absl::StatusOr<v1::Job> FollowJob(const Stubs& stubs, const std::string& id,
                                  WatchMode mode, std::ostream& out,
                                  Curve* curve);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_JOB_FOLLOWER_H_

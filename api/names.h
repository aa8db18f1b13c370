// The one table of names of the API's enums, as users type and read them
// (CLI flags and tables, server log lines, reports): job states
// ("queued", "running", ...), stop reasons ("target_reached", ...),
// emulator kinds and training algorithms.
#ifndef ROBOEMU_API_NAMES_H_
#define ROBOEMU_API_NAMES_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "roboemu/v1/trainer.pb.h"
#include "roboemu/v1/types.pb.h"

namespace roboemu::api {

// queued, running, succeeded, stopped, failed, interrupted; "unspecified"
// for any other value.
std::string JobStateName(v1::JobState state);
// The inverse of JobStateName for the six states. InvalidArgument
// "job state: must be one of queued, ..., got \"<name>\"" otherwise.
absl::StatusOr<v1::JobState> JobStateFromName(absl::string_view name);
// The six names in the enum's order.
std::vector<std::string> JobStateNames();

// max_cycles, target_reached, time_limit, stop_requested; "-" for
// STOP_REASON_UNSPECIFIED (a job that has not ended) and unknown values.
std::string StopReasonName(v1::StopReason reason);

// sensors, dynamics; "?" for any other value.
std::string EmulatorKindName(v1::EmulatorKind kind);

// online_fresh, online_cycled, batch, rprop, adam, lm; "unspecified" for
// any other value.
std::string AlgorithmName(v1::Algorithm algorithm);
// The names AlgorithmFromName accepts: those of AlgorithmName and
// levenberg_marquardt, the long name of lm.
const std::map<std::string, v1::Algorithm>& AlgorithmNames();
// InvalidArgument "algorithm: must be one of ..., got \"<name>\"" for a
// name not in AlgorithmNames().
absl::StatusOr<v1::Algorithm> AlgorithmFromName(absl::string_view name);

}  // namespace roboemu::api

#endif  // ROBOEMU_API_NAMES_H_

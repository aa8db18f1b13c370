#include "api/names.h"

#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/types/span.h"

namespace roboemu::api {
namespace {

template <typename Enum>
using NameTable = absl::Span<const std::pair<Enum, const char*>>;

constexpr std::pair<v1::JobState, const char*> kJobStates[] = {
    {v1::JOB_STATE_QUEUED, "queued"},
    {v1::JOB_STATE_RUNNING, "running"},
    {v1::JOB_STATE_SUCCEEDED, "succeeded"},
    {v1::JOB_STATE_STOPPED, "stopped"},
    {v1::JOB_STATE_FAILED, "failed"},
    {v1::JOB_STATE_INTERRUPTED, "interrupted"}};

constexpr std::pair<v1::StopReason, const char*> kStopReasons[] = {
    {v1::STOP_REASON_MAX_CYCLES, "max_cycles"},
    {v1::STOP_REASON_TARGET_REACHED, "target_reached"},
    {v1::STOP_REASON_TIME_LIMIT, "time_limit"},
    {v1::STOP_REASON_STOP_REQUESTED, "stop_requested"}};

constexpr std::pair<v1::EmulatorKind, const char*> kEmulatorKinds[] = {
    {v1::EMULATOR_KIND_SENSORS, "sensors"},
    {v1::EMULATOR_KIND_DYNAMICS, "dynamics"},
    {v1::EMULATOR_KIND_CONTROLLER, "controller"}};

constexpr std::pair<v1::Algorithm, const char*> kAlgorithms[] = {
    {v1::ALGORITHM_ONLINE_FRESH, "online_fresh"},
    {v1::ALGORITHM_ONLINE_CYCLED, "online_cycled"},
    {v1::ALGORITHM_BATCH, "batch"},
    {v1::ALGORITHM_RPROP, "rprop"},
    {v1::ALGORITHM_ADAM, "adam"},
    {v1::ALGORITHM_LEVENBERG_MARQUARDT, "lm"}};

template <typename Enum>
std::string NameOf(NameTable<Enum> table, Enum value, const char* fallback) {
  for (const auto& [v, name] : table) {
    if (v == value) return name;
  }
  return fallback;
}

// InvalidArgument "<what>: must be one of <names>, got \"<name>\"".
absl::Status UnknownName(absl::string_view what,
                         const std::vector<std::string>& names,
                         absl::string_view name) {
  return absl::InvalidArgumentError(absl::StrCat(what, ": must be one of ",
                                                 absl::StrJoin(names, ", "),
                                                 ", got \"", name, "\""));
}

}  // namespace

std::string JobStateName(v1::JobState state) {
  return NameOf<v1::JobState>(kJobStates, state, "unspecified");
}

std::vector<std::string> JobStateNames() {
  std::vector<std::string> names;
  for (const auto& [state, name] : kJobStates) names.push_back(name);
  return names;
}

absl::StatusOr<v1::JobState> JobStateFromName(absl::string_view name) {
  for (const auto& [state, n] : kJobStates) {
    if (name == n) return state;
  }
  return UnknownName("job state", JobStateNames(), name);
}

std::string StopReasonName(v1::StopReason reason) {
  return NameOf<v1::StopReason>(kStopReasons, reason, "-");
}

std::string EmulatorKindName(v1::EmulatorKind kind) {
  return NameOf<v1::EmulatorKind>(kEmulatorKinds, kind, "?");
}

std::string AlgorithmName(v1::Algorithm algorithm) {
  return NameOf<v1::Algorithm>(kAlgorithms, algorithm, "unspecified");
}

const std::map<std::string, v1::Algorithm>& AlgorithmNames() {
  static const auto* const names = [] {
    auto* map = new std::map<std::string, v1::Algorithm>;
    for (const auto& [algorithm, name] : kAlgorithms) {
      map->emplace(name, algorithm);
    }
    map->emplace("levenberg_marquardt", v1::ALGORITHM_LEVENBERG_MARQUARDT);
    return map;
  }();
  return *names;
}

absl::StatusOr<v1::Algorithm> AlgorithmFromName(absl::string_view name) {
  const auto& names = AlgorithmNames();
  if (auto it = names.find(std::string(name)); it != names.end()) {
    return it->second;
  }
  std::vector<std::string> known;
  for (const auto& [n, algorithm] : names) known.push_back(n);
  return UnknownName("algorithm", known, name);
}

}  // namespace roboemu::api

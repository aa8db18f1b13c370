#include "client/api_compat.h"

#include <array>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "core/emulator/emulator_spec.h"

namespace roboemu::api {
namespace {

constexpr std::array<std::pair<const char*, v1::JobState>, 6> kJobStates = {{
    {"queued", v1::JOB_STATE_QUEUED},
    {"running", v1::JOB_STATE_RUNNING},
    {"succeeded", v1::JOB_STATE_SUCCEEDED},
    {"stopped", v1::JOB_STATE_STOPPED},
    {"failed", v1::JOB_STATE_FAILED},
    {"interrupted", v1::JOB_STATE_INTERRUPTED},
}};

// Core names its fields "vehicle.width", "environment.name"; the API names
// them by their proto path. `from` must be a whole leading segment.
absl::Status RenameField(const absl::Status& status, absl::string_view from,
                         absl::string_view to) {
  if (status.ok()) return status;
  absl::string_view message = status.message();
  if (!absl::ConsumePrefix(&message, from) ||
      (!message.empty() && message[0] != '.' && message[0] != ':' &&
       message[0] != '[')) {
    return status;
  }
  return absl::Status(status.code(), absl::StrCat(to, message));
}

}  // namespace

absl::Status FromGrpcStatus(const grpc::Status& status) {
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()),
                      status.error_message());
}

std::string JobStateName(v1::JobState state) {
  for (const auto& [name, value] : kJobStates) {
    if (value == state) return name;
  }
  return "unspecified";
}

absl::StatusOr<v1::JobState> JobStateFromName(absl::string_view name) {
  for (const auto& [known, value] : kJobStates) {
    if (name == known) return value;
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "job state: must be one of queued, running, succeeded, stopped, failed, "
      "interrupted, got \"",
      name, "\""));
}

std::string StopReasonName(v1::StopReason reason) {
  switch (reason) {
    case v1::STOP_REASON_MAX_CYCLES:
      return "max_cycles";
    case v1::STOP_REASON_TARGET_REACHED:
      return "target_reached";
    case v1::STOP_REASON_TIME_LIMIT:
      return "time_limit";
    case v1::STOP_REASON_STOP_REQUESTED:
      return "stop_requested";
    default:
      return "-";
  }
}

std::string EmulatorKindName(v1::EmulatorKind kind) {
  switch (kind) {
    case v1::EMULATOR_KIND_SENSORS:
      return "sensors";
    case v1::EMULATOR_KIND_DYNAMICS:
      return "dynamics";
    default:
      return "unspecified";
  }
}

bool IsTerminal(v1::JobState state) {
  return state == v1::JOB_STATE_SUCCEEDED || state == v1::JOB_STATE_STOPPED ||
         state == v1::JOB_STATE_FAILED || state == v1::JOB_STATE_INTERRUPTED;
}

absl::StatusOr<VehicleGeometry> VehicleFromProto(
    const v1::VehicleGeometry& proto, const VehicleGeometry& base,
    absl::string_view path) {
  VehicleGeometry g = base;
  if (proto.has_width()) g.width = proto.width();
  if (proto.has_dist_axle_rear()) g.dist_axle_rear = proto.dist_axle_rear();
  if (proto.has_dist_axle_front()) g.dist_axle_front = proto.dist_axle_front();
  if (proto.has_sensor_range()) g.sensor_range = proto.sensor_range();
  if (proto.has_right_sensors()) g.right_sensors = proto.right_sensors();
  if (proto.has_left_sensors()) g.left_sensors = proto.left_sensors();
  if (proto.has_front_sensors()) g.front_sensors = proto.front_sensors();
  if (proto.has_rear_sensors()) g.rear_sensors = proto.rear_sensors();
  absl::Status status =
      RenameField(ValidateVehicleGeometry(g), "vehicle", path);
  if (!status.ok()) return status;
  return g;
}

absl::StatusOr<Environment> EnvironmentFromProto(const v1::Environment& proto,
                                                 absl::string_view path) {
  Environment env;
  if (proto.walls_size() > 0) {
    env.name = proto.name().empty() ? "custom" : proto.name();
    for (const v1::Wall& w : proto.walls()) {
      env.walls.push_back(Wall{{w.normal().x(), w.normal().y()}, w.offset()});
    }
  } else if (proto.name() == "open") {
    env.name = "open";
  } else {
    absl::StatusOr<Environment> named = NamedEnvironment(
        proto.name().empty() ? "straight" : proto.name(),
        proto.has_wall_thickness() ? proto.wall_thickness()
                                   : EmulatorSpec().wall_thickness);
    if (!named.ok()) {
      return RenameField(named.status(), "environment", path);
    }
    env = *std::move(named);
  }
  absl::Status status =
      RenameField(ValidateEnvironment(env), "environment", path);
  if (!status.ok()) return status;
  return env;
}

}  // namespace roboemu::api

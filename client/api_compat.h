// The proto <-> core conversions and enum names the client needs, in the
// namespace and with the names of the shared api/ library, so that this file
// pair can be deleted once the client links that library.
#ifndef ROBOEMU_CLIENT_API_COMPAT_H_
#define ROBOEMU_CLIENT_API_COMPAT_H_

#include <grpcpp/support/status.h>

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/world/environment.h"
#include "core/world/vehicle.h"
#include "roboemu/v1/trainer.pb.h"
#include "roboemu/v1/types.pb.h"

namespace roboemu::api {

// Returns the gRPC status as an absl::Status (the codes map 1:1; the
// message is kept).
absl::Status FromGrpcStatus(const grpc::Status& status);

// "queued", "running", "succeeded", "stopped", "failed", "interrupted";
// "unspecified" for any other value.
std::string JobStateName(v1::JobState state);

// The inverse of JobStateName for the six states; InvalidArgument naming
// the value otherwise.
absl::StatusOr<v1::JobState> JobStateFromName(absl::string_view name);

// "max_cycles", "target_reached", "time_limit", "stop_requested"; "-" when
// unset (the job has not stopped).
std::string StopReasonName(v1::StopReason reason);

// "sensors", "dynamics"; "unspecified" otherwise.
std::string EmulatorKindName(v1::EmulatorKind kind);

// True for the states a job never leaves: SUCCEEDED, STOPPED, FAILED and
// INTERRUPTED (until resumed).
bool IsTerminal(v1::JobState state);

// Returns `base` with the set fields of `proto` applied, validated;
// InvalidArgument naming the field under `path` ("spec.vehicle.width: ...").
absl::StatusOr<VehicleGeometry> VehicleFromProto(
    const v1::VehicleGeometry& proto, const VehicleGeometry& base,
    absl::string_view path);

// The walls if given, else the named layout ("straight" when the name is
// empty, none for "open"); InvalidArgument naming the field under `path`.
absl::StatusOr<Environment> EnvironmentFromProto(const v1::Environment& proto,
                                                 absl::string_view path);

}  // namespace roboemu::api

#endif  // ROBOEMU_CLIENT_API_COMPAT_H_

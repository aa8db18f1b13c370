// Conversions between the v1 world messages (vehicle, dynamics,
// environment, pose, control, emulator spec) and the core structs. Every
// *FromProto validates: an invalid field gives InvalidArgument naming its
// proto field path (`path` is the message's own path in the request); a NaN
// or Inf anywhere is rejected the same way.
#ifndef ROBOEMU_API_WORLD_CONVERSIONS_H_
#define ROBOEMU_API_WORLD_CONVERSIONS_H_

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/emulator/emulator_spec.h"
#include "core/world/dynamics.h"
#include "core/world/environment.h"
#include "core/world/vehicle.h"
#include "roboemu/v1/types.pb.h"

namespace roboemu::api {

// Walls of an environment given by walls, at most.
inline constexpr int kMaxWalls = 64;

// Each returns `base` with the set fields of `proto` applied, validated.
absl::StatusOr<VehicleGeometry> VehicleFromProto(
    const v1::VehicleGeometry& proto, const VehicleGeometry& base,
    absl::string_view path);
absl::StatusOr<DynamicsOptions> DynamicsFromProto(
    const v1::DynamicsOptions& proto, const DynamicsOptions& base,
    absl::string_view path);
// Walls if given (at most kMaxWalls), else the named layout ("straight"
// when empty). Names follow api/text_fields.h.
absl::StatusOr<Environment> EnvironmentFromProto(const v1::Environment& proto,
                                                 absl::string_view path);
// The standard emulator `proto.base` ("en1" when empty) with the set fields
// of `proto` applied. Names follow api/text_fields.h.
absl::StatusOr<EmulatorSpec> EmulatorSpecFromProto(
    const v1::EmulatorSpec& proto, absl::string_view path);
absl::StatusOr<Pose> PoseFromProto(const v1::Pose& proto,
                                   absl::string_view path);
absl::StatusOr<Control> ControlFromProto(const v1::Control& proto,
                                         const DynamicsOptions& dynamics,
                                         absl::string_view path);

// Each sets every field of `proto`.
void VehicleToProto(const VehicleGeometry& vehicle, v1::VehicleGeometry* proto);
void DynamicsToProto(const DynamicsOptions& dynamics,
                     v1::DynamicsOptions* proto);
void EnvironmentToProto(const Environment& environment, double wall_thickness,
                        v1::Environment* proto);
void EmulatorSpecToProto(const EmulatorSpec& spec, v1::EmulatorSpec* proto);
void PoseToProto(const Pose& pose, v1::Pose* proto);
v1::EmulatorKind EmulatorKindToProto(EmulatorKind kind);

}  // namespace roboemu::api

#endif  // ROBOEMU_API_WORLD_CONVERSIONS_H_

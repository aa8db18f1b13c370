// Conversions between the v1 protos and the core structs. Every *FromProto
// validates: an invalid field gives InvalidArgument naming its proto field
// path ("options.hidden_units: must be in [1, 4096], got 0",
// "inputs[3]: must have 3 values, got 2"); a NaN or Inf anywhere in a
// request is rejected the same way.
#ifndef ROBOEMU_SERVER_PROTO_CONVERSIONS_H_
#define ROBOEMU_SERVER_PROTO_CONVERSIONS_H_

#include <google/protobuf/message.h>
#include <google/protobuf/repeated_field.h>
#include <google/protobuf/timestamp.pb.h>

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "core/world/dynamics.h"
#include "core/base/eigen.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/encoding.h"
#include "core/world/environment.h"
#include "core/emulator/trained_emulator.h"
#include "core/training/trainer.h"
#include "core/world/vehicle.h"
#include "roboemu/v1/emulators.pb.h"
#include "roboemu/v1/simulator.pb.h"
#include "roboemu/v1/trainer.pb.h"
#include "roboemu/v1/types.pb.h"
#include "server/job_store.h"

namespace roboemu::server {

// Returns InvalidArgument naming the first double or float field (as
// `path`.field[index]) of `message` that is NaN or infinite.
absl::Status CheckFinite(const google::protobuf::Message& message,
                         absl::string_view path);

// Returns `status` with a leading "from" in its message replaced by "to"
// (core names fields "vehicle.width"; the API names them by proto path).
absl::Status RenameField(const absl::Status& status, absl::string_view from,
                         absl::string_view to);

// Each returns `base` with the set fields of `proto` applied, validated;
// `path` is the proto field path used in errors.
absl::StatusOr<VehicleGeometry> VehicleFromProto(
    const v1::VehicleGeometry& proto, const VehicleGeometry& base,
    absl::string_view path);
absl::StatusOr<DynamicsOptions> DynamicsFromProto(
    const v1::DynamicsOptions& proto, const DynamicsOptions& base,
    absl::string_view path);
// Walls if given, else the named layout ("straight" when empty).
absl::StatusOr<Environment> EnvironmentFromProto(const v1::Environment& proto,
                                                 absl::string_view path);
// Unset fields keep `base`'s. Whether the encoding fits an emulator is
// checked by ValidateEncoding (ResolveStartJobRequest does).
absl::StatusOr<EmulatorEncoding> EncodingFromProto(
    const v1::EmulatorEncoding& proto, const EmulatorEncoding& base,
    absl::string_view path);
// Every field but `encoding` (see EncodingFromProto).
absl::StatusOr<TrainingOptions> TrainingOptionsFromProto(
    const v1::TrainingOptions& proto, const TrainingOptions& base,
    absl::string_view path);
absl::StatusOr<EmulatorSpec> EmulatorSpecFromProto(
    const v1::EmulatorSpec& proto, absl::string_view path);
absl::StatusOr<Pose> PoseFromProto(const v1::Pose& proto,
                                   absl::string_view path);
absl::StatusOr<Control> ControlFromProto(const v1::Control& proto,
                                         const DynamicsOptions& dynamics,
                                         absl::string_view path);

// A StartJobRequest resolved against its preset.
struct ResolvedJob {
  EmulatorSpec spec;
  TrainingOptions options;
  EmulatorEncoding encoding;  // options.encoding of the request
  std::string preset;  // empty without one
};
absl::StatusOr<ResolvedJob> ResolveStartJobRequest(
    const v1::StartJobRequest& request);

// Returns rows as a rows x `width` matrix; InvalidArgument naming
// `path`[row] for a wrong width or a non-finite value.
absl::StatusOr<MatrixXd> MatrixFromRows(
    const google::protobuf::RepeatedPtrField<v1::Row>& rows, int width,
    absl::string_view path);
// Appends each row of `matrix` to `rows`.
void MatrixToRows(const MatrixXd& matrix,
                  google::protobuf::RepeatedPtrField<v1::Row>* rows);

void VehicleToProto(const VehicleGeometry& vehicle, v1::VehicleGeometry* proto);
void DynamicsToProto(const DynamicsOptions& dynamics,
                     v1::DynamicsOptions* proto);
void EnvironmentToProto(const Environment& environment, double wall_thickness,
                        v1::Environment* proto);
void EmulatorSpecToProto(const EmulatorSpec& spec, v1::EmulatorSpec* proto);
void PoseToProto(const Pose& pose, v1::Pose* proto);
// Every field set.
void EncodingToProto(const EmulatorEncoding& encoding,
                     v1::EmulatorEncoding* proto);
// Sets the query widths (num_inputs, num_outputs), the network's shape
// (hidden_units, hidden_layers, network_inputs, network_outputs) and the
// encoding of `model`.
void NetworkShapeToProto(const TrainedEmulator& emulator, v1::Model* model);
v1::Algorithm AlgorithmToProto(Algorithm algorithm);
v1::StopReason StopReasonToProto(StopReason reason);
void CurvePointToProto(const CycleReport& point, v1::CurvePoint* proto);

// Leaves `proto` cleared for InfinitePast (unset).
void TimeToProto(absl::Time time, google::protobuf::Timestamp* proto);
absl::Time TimeFromProto(const google::protobuf::Timestamp& proto);

// Returns the API view of a stored job (DataLoss if its request is corrupt).
absl::StatusOr<v1::Job> JobToProto(const JobRecord& job);
// Returns the stored model's metadata (DataLoss if corrupt).
absl::StatusOr<v1::Model> ModelToProto(const ModelRecord& model);

// Page tokens of newest-first listings: "<unix micros>/<id>".
std::string CursorToPageToken(absl::Time time, absl::string_view id);
absl::StatusOr<ListCursor> CursorFromPageToken(absl::string_view token,
                                               absl::string_view path);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_PROTO_CONVERSIONS_H_

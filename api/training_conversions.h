// Conversions between the v1 training messages (options, encoding,
// algorithm, stop reason, curve point) and the core structs. *FromProto
// validate as api/world_conversions.h does.
#ifndef ROBOEMU_API_TRAINING_CONVERSIONS_H_
#define ROBOEMU_API_TRAINING_CONVERSIONS_H_

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/emulator/encoding.h"
#include "core/training/trainer.h"
#include "roboemu/v1/trainer.pb.h"
#include "roboemu/v1/types.pb.h"

namespace roboemu::api {

// Unset fields keep `base`'s. Whether the encoding fits an emulator is
// checked by ValidateEmulatorTraining (core/emulator/emulator_training.h).
absl::StatusOr<EmulatorEncoding> EncodingFromProto(
    const v1::EmulatorEncoding& proto, const EmulatorEncoding& base,
    absl::string_view path);
// Every field but `encoding` (see EncodingFromProto); unset fields keep
// `base`'s.
absl::StatusOr<TrainingOptions> TrainingOptionsFromProto(
    const v1::TrainingOptions& proto, const TrainingOptions& base,
    absl::string_view path);

// Sets every field.
void EncodingToProto(const EmulatorEncoding& encoding,
                     v1::EmulatorEncoding* proto);
v1::Algorithm AlgorithmToProto(Algorithm algorithm);
v1::StopReason StopReasonToProto(StopReason reason);
void CurvePointToProto(const CycleReport& point, v1::CurvePoint* proto);

}  // namespace roboemu::api

#endif  // ROBOEMU_API_TRAINING_CONVERSIONS_H_

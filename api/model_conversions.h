// A trained emulator or controller described as v1::Model metadata.
#ifndef ROBOEMU_API_MODEL_CONVERSIONS_H_
#define ROBOEMU_API_MODEL_CONVERSIONS_H_

#include "absl/strings/string_view.h"
#include "core/controller/controller_model.h"
#include "core/emulator/trained_emulator.h"
#include "roboemu/v1/emulators.pb.h"

namespace roboemu::api {

// Sets the query widths (num_inputs, num_outputs), the network's shape
// (hidden_units, hidden_layers, network_inputs, network_outputs) and the
// encoding of `model`.
void NetworkShapeToProto(const TrainedEmulator& emulator, v1::Model* model);

// Returns the metadata that follows from the emulator alone: kind, spec,
// environment, shape, input and output names.
v1::Model DescribeEmulator(const TrainedEmulator& emulator);

// Returns the metadata of a controller (docs/model.md §10's columns): kind
// controller, its task's `environment`, its shape, inputs r0..r33,
// lane_cos, lane_sin and output steer.
v1::Model DescribeController(const ControllerModel& model,
                             absl::string_view environment);

}  // namespace roboemu::api

#endif  // ROBOEMU_API_MODEL_CONVERSIONS_H_

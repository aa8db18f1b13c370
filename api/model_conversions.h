// A trained emulator described as v1::Model metadata.
#ifndef ROBOEMU_API_MODEL_CONVERSIONS_H_
#define ROBOEMU_API_MODEL_CONVERSIONS_H_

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

}  // namespace roboemu::api

#endif  // ROBOEMU_API_MODEL_CONVERSIONS_H_

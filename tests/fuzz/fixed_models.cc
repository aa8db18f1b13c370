#include "tests/fuzz/fixed_models.h"

#include <utility>

#include "core/base/random.h"
#include "core/base/status_macros.h"
#include "core/emulator/emulator_spec.h"
#include "core/nn/network.h"

namespace roboemu::fuzz {

absl::StatusOr<std::shared_ptr<const TrainedEmulator>> FixedEmulator(
    absl::string_view name, int hidden_units, const EmulatorEncoding& encoding,
    int hidden_layers) {
  ASSIGN_OR_RETURN(EmulatorSpec spec, StandardEmulatorSpec(name));
  ASSIGN_OR_RETURN(FeatureEncoder encoder,
                   FeatureEncoder::Create(spec, encoding));
  NetworkWeights network;
  network.num_inputs = encoder.num_features();
  network.hidden_units = hidden_units;
  network.hidden_layers = hidden_layers;
  network.num_outputs = encoder.num_network_outputs();
  network.weights.resize(
      NumNetworkParameters(network.num_inputs, network.hidden_units,
                           network.num_outputs, hidden_layers));
  // Small weights keep the tanh units out of saturation, so the outputs
  // and Jacobians depend on the inputs.
  Rng rng(20260101);
  for (Eigen::Index i = 0; i < network.weights.size(); ++i) {
    network.weights[i] = Uniform(rng, -0.5, 0.5);
  }
  return TrainedEmulator::Create(std::move(spec), encoding, std::move(network));
}

}  // namespace roboemu::fuzz

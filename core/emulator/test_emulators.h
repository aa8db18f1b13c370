// Small emulators and networks for the tests that need one (first those of
// TrainedEmulator): fixed hand-written ones, constant ones and random ones
// of every encoding.
#ifndef ROBOEMU_CORE_EMULATOR_TEST_EMULATORS_H_
#define ROBOEMU_CORE_EMULATOR_TEST_EMULATORS_H_

#include <cstdint>
#include <memory>

#include "core/base/random.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/encoding.h"
#include "core/emulator/trained_emulator.h"
#include "core/nn/network.h"

namespace roboemu::test_emulators {

// A sensors emulator with a single right sensor: 3 inputs, 1 output.
// x in [0, 6], y in [0, 4], theta in [-pi, pi]; the reading in [-3, 3].
inline EmulatorSpec TinySpec() {
  EmulatorSpec s = *StandardEmulatorSpec("en1");
  s.name = "tiny \"one\"";
  s.vehicle.left_sensors = s.vehicle.front_sensors = s.vehicle.rear_sensors = 0;
  s.vehicle.right_sensors = 1;
  s.y = {0, 4};
  return s;
}

// 3-2-1: W1 = [[0.5, -0.25, 1.0], [0.1, 0.2, -0.3]], b1 = [0.05, -0.1],
// W2 = [[0.7, -1.2]], b2 = [0.3], column-major blocks.
inline NetworkWeights TinyNetwork() {
  NetworkWeights n;
  n.num_inputs = 3;
  n.hidden_units = 2;
  n.num_outputs = 1;
  n.weights.resize(11);
  n.weights << 0.5, 0.1, -0.25, 0.2, 1.0, -0.3, 0.05, -0.1, 0.7, -1.2, 0.3;
  return n;
}

// A network of this shape with every weight `value`.
inline NetworkWeights ConstantNetwork(int inputs, int hidden, int outputs,
                                      int layers, double value) {
  NetworkWeights n;
  n.num_inputs = inputs;
  n.hidden_units = hidden;
  n.num_outputs = outputs;
  n.hidden_layers = layers;
  n.weights = VectorXd::Constant(
      NumNetworkParameters(inputs, hidden, outputs, layers), value);
  return n;
}

// A network of this shape with weights uniform in [-1, 1] from Rng(seed).
inline NetworkWeights RandomNetwork(int inputs, int hidden, int outputs,
                                    int layers, uint64_t seed) {
  NetworkWeights n = ConstantNetwork(inputs, hidden, outputs, layers, 0.0);
  Rng rng(seed);
  for (Eigen::Index i = 0; i < n.weights.size(); ++i) {
    n.weights[i] = Uniform(rng, -1, 1);
  }
  return n;
}

// An emulator of `spec_name` with `encoding` and a random network with 7
// units per hidden layer that fits; null if they do not fit each other.
inline std::shared_ptr<const TrainedEmulator> RandomEmulator(
    const char* spec_name, const EmulatorEncoding& encoding, int layers = 1) {
  const EmulatorSpec spec = *StandardEmulatorSpec(spec_name);
  const absl::StatusOr<FeatureEncoder> encoder =
      FeatureEncoder::Create(spec, encoding);
  if (!encoder.ok()) return nullptr;
  auto e = TrainedEmulator::Create(
      spec, encoding,
      RandomNetwork(encoder->num_features(), 7, encoder->num_network_outputs(),
                    layers, 17));
  return e.ok() ? *e : nullptr;
}

inline EmulatorEncoding MakeEncoding(EmulatorForm form, bool cos_sin,
                                     bool relative, bool flag = false) {
  EmulatorEncoding e;
  e.form = form;
  e.heading_cos_sin = cos_sin;
  e.relative_obstacles = relative;
  e.straight_flag = flag;
  return e;
}

}  // namespace roboemu::test_emulators

#endif  // ROBOEMU_CORE_EMULATOR_TEST_EMULATORS_H_

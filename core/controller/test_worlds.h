// Test helpers (header only, for the *_test.cc files of this layer):
// small random emulators and controllers.
#ifndef ROBOEMU_CORE_CONTROLLER_TEST_WORLDS_H_
#define ROBOEMU_CORE_CONTROLLER_TEST_WORLDS_H_

#include <cstdint>
#include <memory>
#include <string>

#include "core/base/random.h"
#include "core/controller/controller.h"
#include "core/controller/emulated_world.h"
#include "core/controller/task.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/encoding.h"
#include "core/emulator/trained_emulator.h"
#include "core/nn/network.h"

namespace roboemu {
namespace testing_worlds {

// A per-sensor encoding with cos/sin headings (and relative obstacles when
// `obstacles`), without the flags, whose jumps a finite difference would
// cross.
inline EmulatorEncoding SmoothPerSensor(bool obstacles) {
  EmulatorEncoding e;
  e.form = EmulatorForm::kPerSensor;
  e.heading_cos_sin = true;
  e.relative_obstacles = obstacles;
  return e;
}

// Returns an emulator of the standard spec `name` ("en1", "en3", "dyn1")
// with random weights uniform in [-range, range]; null on error.
inline std::shared_ptr<const TrainedEmulator> RandomEmulator(
    const std::string& name, const EmulatorEncoding& encoding, int hidden,
    int layers, double range, uint64_t seed) {
  absl::StatusOr<EmulatorSpec> spec = StandardEmulatorSpec(name);
  if (!spec.ok()) return nullptr;
  absl::StatusOr<FeatureEncoder> encoder =
      FeatureEncoder::Create(*spec, encoding);
  if (!encoder.ok()) return nullptr;
  NetworkWeights network;
  network.num_inputs = encoder->num_features();
  network.hidden_units = hidden;
  network.hidden_layers = layers;
  network.num_outputs = encoder->num_network_outputs();
  network.weights.resize(NumNetworkParameters(network.num_inputs, hidden,
                                              network.num_outputs, layers));
  Rng rng(seed);
  for (Eigen::Index i = 0; i < network.weights.size(); ++i) {
    network.weights(i) = Uniform(rng, -range, range);
  }
  absl::StatusOr<std::shared_ptr<const TrainedEmulator>> emulator =
      TrainedEmulator::Create(*spec, encoding, std::move(network));
  return emulator.ok() ? *emulator : nullptr;
}

// Returns a random dynamics emulator with the straight-motion flag.
inline std::shared_ptr<const TrainedEmulator> RandomDynamics(uint64_t seed) {
  EmulatorEncoding flag;
  flag.straight_flag = true;
  return RandomEmulator("dyn1", flag, 8, 2, 0.5, seed);
}

// Returns a world of small random emulators for `task`: en1-like for one
// vehicle, en3-like for two, and RandomDynamics.
inline EmulatedWorld RandomWorld(const Task& task, uint64_t seed) {
  const bool two = task.vehicles.size() == 2;
  return *EmulatedWorld::Create(
      task,
      RandomEmulator(two ? "en3" : "en1", SmoothPerSensor(two), 8, 2, 0.5,
                     seed),
      RandomDynamics(seed + 1));
}

// Returns a 2 x 32 controller for `task` whose outputs reach well into
// tanh's curve (output layer uniform in [-1, 1]).
inline Controller RandomController(const Task& task, uint64_t seed) {
  Rng rng(seed);
  return *Controller::CreateInitial(ControllerOptionsFor(task), 1.0, rng);
}

// Returns `controller` with weights + t * direction.
inline Controller Moved(const Controller& controller, const VectorXd& direction,
                        double t) {
  NetworkWeights w = controller.network();
  w.weights += t * direction;
  return *Controller::Create(controller.options(), std::move(w));
}

}  // namespace testing_worlds
}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_TEST_WORLDS_H_

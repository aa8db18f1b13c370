// The trained controller of docs/model.md §10: a tanh network from a
// vehicle's readings and lane direction to its steering angle.
//
// Network: NumControllerInputs(num_sensors) inputs -> hidden_layers x
// hidden_units tanh -> 1 linear output y, with the weights in the
// NetworkWeights layout (core/nn/network.h), so the network can be stored
// and evaluated like any model. Scaling outside the network:
//   network input = (r0 / R, ..., r{n-1} / R, lane_cos, lane_sin),
//   steer = max_steer * tanh(y),
// where R is the sensor range; readings then lie in [-1, 1] like the
// lane's cos and sin.
#ifndef ROBOEMU_CORE_CONTROLLER_CONTROLLER_H_
#define ROBOEMU_CORE_CONTROLLER_CONTROLLER_H_

#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/base/eigen.h"
#include "core/base/random.h"
#include "core/controller/steering_policy.h"
#include "core/controller/task.h"
#include "core/nn/network.h"
#include "core/world/dynamics.h"
#include "core/world/vehicle.h"

namespace roboemu {

struct ControllerOptions {
  // Tanh hidden layers (in [1, 4]) and units per layer (in [1, 1024]).
  int hidden_units = 32;
  int hidden_layers = 2;
  // Readings per vehicle (docs/model.md §2).
  int num_sensors = NumSensors(VehicleGeometry());
  // R: readings enter the network divided by it.
  double sensor_range = VehicleGeometry().sensor_range;
  // Output bound: steer = max_steer * tanh(y).
  double max_steer = DynamicsOptions().max_steer;
  // |steer| below this is straight motion (evaluation's exact mapping).
  double straight_below = kDefaultStraightBelow;
};

// Returns the options with the task's sensors, range and max_steer.
ControllerOptions ControllerOptionsFor(const Task& task);

// Returns OK or InvalidArgument naming the field, e.g.
// "controller.hidden_units: must be in [1, 1024], got 0".
absl::Status ValidateControllerOptions(const ControllerOptions& options);

// Immutable after Create; Steer, Forward and Backward are const and use no
// member scratch space, so any number of threads may share one Controller.
class Controller : public SteeringPolicy {
 public:
  // What Forward keeps for Backward: the network's input and every hidden
  // layer's activations (one column per vehicle), and tanh(y).
  struct Tape {
    std::vector<MatrixXd> activations;
    VectorXd squashed;
  };

  // Returns InvalidArgument for bad options or weights of another shape.
  static absl::StatusOr<Controller> Create(const ControllerOptions& options,
                                           NetworkWeights network);
  // Initial weights from `rng`: every hidden layer by the Nguyen-Widrow
  // rule, the output layer uniform in [-output_range, output_range]
  // (InitialNetworkWeights, core/nn/deep_mlp.h).
  static absl::StatusOr<Controller> CreateInitial(
      const ControllerOptions& options, double output_range, Rng& rng);

  const ControllerOptions& options() const { return options_; }
  const NetworkWeights& network() const { return network_; }
  int num_inputs() const { return network_.num_inputs; }
  int num_parameters() const {
    return static_cast<int>(network_.weights.size());
  }

  // SteeringPolicy: evaluates the network with EvaluateNetwork, as a stored
  // model is queried.
  void Steer(const Eigen::Ref<const MatrixXd>& inputs,
             Eigen::Ref<VectorXd> steer) const override;

  // The same steering angles, keeping what Backward needs in *tape.
  void Forward(const Eigen::Ref<const MatrixXd>& inputs, Tape* tape,
               Eigen::Ref<VectorXd> steer) const;

  // Back-propagates d cost / d steer (one per column of the Forward call):
  // adds d cost / d weights to *d_weights (NetworkWeights layout) and
  // replaces *d_inputs with d cost / d input, in physical units, one column
  // per vehicle.
  void Backward(const Tape& tape, const Eigen::Ref<const VectorXd>& d_steer,
                Eigen::Ref<VectorXd> d_weights, MatrixXd* d_inputs) const;

 private:
  Controller(const ControllerOptions& options, NetworkWeights network);

  // Network input per physical input: 1/R for readings, 1 for cos, sin.
  VectorXd InputScale() const;

  // Constant after construction.
  ControllerOptions options_;
  NetworkWeights network_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_CONTROLLER_H_

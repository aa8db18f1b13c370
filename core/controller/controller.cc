#include "core/controller/controller.h"

#include <cmath>
#include <cstdint>
#include <utility>

#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"
#include "core/controller/option_checks.h"
#include "core/nn/deep_mlp.h"

namespace roboemu {
namespace {

absl::Status OutOfRange(const char* field, const char* rule, double value) {
  return absl::InvalidArgumentError(
      absl::StrFormat("controller.%s: %s, got %g", field, rule, value));
}

}  // namespace

ControllerOptions ControllerOptionsFor(const Task& task) {
  ControllerOptions options;
  options.num_sensors = NumSensors(task.vehicle);
  options.sensor_range = task.vehicle.sensor_range;
  options.max_steer = task.dynamics.max_steer;
  return options;
}

absl::Status ValidateControllerOptions(const ControllerOptions& o) {
  if (o.hidden_units < 1 || o.hidden_units > 1024) {
    return OutOfRange("hidden_units", "must be in [1, 1024]", o.hidden_units);
  }
  if (o.hidden_layers < 1 || o.hidden_layers > 4) {
    return OutOfRange("hidden_layers", "must be in [1, 4]", o.hidden_layers);
  }
  if (o.num_sensors < 1) {
    return OutOfRange("num_sensors", "must be >= 1", o.num_sensors);
  }
  RETURN_IF_ERROR(CheckFields(
      "controller",
      {{"sensor_range", o.sensor_range}, {"max_steer", o.max_steer}},
      /*positive=*/true));
  return CheckFields("controller", {{"straight_below", o.straight_below}},
                     /*positive=*/false);
}

Controller::Controller(const ControllerOptions& options, NetworkWeights network)
    : options_(options), network_(std::move(network)) {}

absl::StatusOr<Controller> Controller::Create(const ControllerOptions& options,
                                              NetworkWeights network) {
  RETURN_IF_ERROR(ValidateControllerOptions(options));
  RETURN_IF_ERROR(ValidateNetworkWeights(network));
  const int inputs = NumControllerInputs(options.num_sensors);
  if (network.num_inputs != inputs || network.num_outputs != 1 ||
      network.hidden_units != options.hidden_units ||
      network.hidden_layers != options.hidden_layers) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "controller.network: must be %d inputs, %d x %d hidden, 1 output; "
        "got %d inputs, %d x %d hidden, %d outputs",
        inputs, options.hidden_layers, options.hidden_units, network.num_inputs,
        network.hidden_layers, network.hidden_units, network.num_outputs));
  }
  return Controller(options, std::move(network));
}

absl::StatusOr<Controller> Controller::CreateInitial(
    const ControllerOptions& options, double output_range, Rng& rng) {
  RETURN_IF_ERROR(ValidateControllerOptions(options));
  NetworkWeights network;
  network.num_inputs = NumControllerInputs(options.num_sensors);
  network.hidden_units = options.hidden_units;
  network.hidden_layers = options.hidden_layers;
  network.num_outputs = 1;
  network.weights = InitialNetworkWeights(
      network.num_inputs, network.hidden_units, network.hidden_layers, 1,
      /*hidden_scale=*/1.0, output_range, rng);
  return Create(options, std::move(network));
}

VectorXd Controller::InputScale() const {
  VectorXd scale = VectorXd::Ones(num_inputs());
  scale.head(options_.num_sensors).setConstant(1.0 / options_.sensor_range);
  return scale;
}

void Controller::Steer(const Eigen::Ref<const MatrixXd>& inputs,
                       Eigen::Ref<VectorXd> steer) const {
  MatrixXd y;
  EvaluateNetwork(network_, InputScale().asDiagonal() * inputs, &y);
  steer = options_.max_steer * y.row(0).transpose().array().tanh();
}

void Controller::Forward(const Eigen::Ref<const MatrixXd>& inputs, Tape* tape,
                         Eigen::Ref<VectorXd> steer) const {
  const int layers = network_.hidden_layers;
  tape->activations.resize(layers + 1);
  tape->activations[0] = InputScale().asDiagonal() * inputs;
  const double* p = network_.weights.data();
  for (int l = 0; l <= layers; ++l) {
    const MatrixXd& below = tape->activations[l];
    const int rows = l == layers ? 1 : network_.hidden_units;
    const Eigen::Index cols = below.rows();
    const Eigen::Map<const MatrixXd> wb(p, rows, cols + 1);
    MatrixXd pre = wb.leftCols(cols) * below;
    pre.colwise() += wb.col(cols);
    if (l == layers) {
      tape->squashed = pre.row(0).transpose().array().tanh();
    } else {
      tape->activations[l + 1] = pre.array().tanh();
    }
    p += int64_t{rows} * (cols + 1);
  }
  steer = options_.max_steer * tape->squashed;
}

void Controller::Backward(const Tape& tape,
                          const Eigen::Ref<const VectorXd>& d_steer,
                          Eigen::Ref<VectorXd> d_weights,
                          MatrixXd* d_inputs) const {
  const int layers = network_.hidden_layers;
  // Offsets of each layer's [W b] block.
  std::vector<int64_t> offsets(layers + 2, 0);
  for (int l = 0; l <= layers; ++l) {
    const int64_t rows = l == layers ? 1 : network_.hidden_units;
    offsets[l + 1] = offsets[l] + rows * (tape.activations[l].rows() + 1);
  }
  // d y = d steer * max_steer * (1 - tanh(y)^2), one row.
  MatrixXd delta = (d_steer.array() * options_.max_steer *
                    (1.0 - tape.squashed.array().square()))
                       .matrix()
                       .transpose();
  for (int l = layers; l >= 0; --l) {
    const MatrixXd& below = tape.activations[l];
    const Eigen::Index rows = delta.rows(), cols = below.rows();
    const Eigen::Map<const MatrixXd> wb(network_.weights.data() + offsets[l],
                                        rows, cols + 1);
    Eigen::Map<MatrixXd> dwb(d_weights.data() + offsets[l], rows, cols + 1);
    dwb.leftCols(cols).noalias() += delta * below.transpose();
    dwb.col(cols) += delta.rowwise().sum();
    MatrixXd d_below = wb.leftCols(cols).transpose() * delta;
    if (l > 0) {
      delta = d_below.array() * (1.0 - below.array().square());
    } else {
      *d_inputs = InputScale().asDiagonal() * d_below;
    }
  }
}

}  // namespace roboemu

#include "core/nn/network.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/nn/deep_mlp.h"
#include "core/nn/mlp.h"

namespace roboemu {
namespace {

// NetworkJacobian for hidden_layers > 1: the chain rule layer by layer,
// J_l = diag(1 - h_l^2) W_l J_{l-1} with J_0 = I, then J = W_out J_L.
void DeepJacobian(const NetworkWeights& network,
                  const Eigen::Ref<const VectorXd>& scaled_input,
                  MatrixXd* jacobian) {
  const int h = network.hidden_units;
  const double* p = network.weights.data();
  VectorXd activation = scaled_input;
  MatrixXd chain = MatrixXd::Identity(network.num_inputs, network.num_inputs);
  for (int l = 0; l < network.hidden_layers; ++l) {
    const int fan_in = l == 0 ? network.num_inputs : h;
    const Eigen::Map<const MatrixXd> w(p, h, fan_in);
    const Eigen::Map<const VectorXd> b(p + int64_t{h} * fan_in, h);
    MatrixXd pre = w * activation + b;
    TanhInPlace<double>(pre);
    activation = pre.col(0);
    const VectorXd slope = 1.0 - activation.array().square();
    chain = slope.asDiagonal() * (w * chain);
    p += int64_t{h} * (fan_in + 1);
  }
  const Eigen::Map<const MatrixXd> w_out(p, network.num_outputs, h);
  *jacobian = w_out * chain;
}

}  // namespace

int NumNetworkParameters(int num_inputs, int hidden_units, int num_outputs,
                         int hidden_layers) {
  if (hidden_layers == 1) {
    return MlpNumParameters(num_inputs, hidden_units, num_outputs);
  }
  return static_cast<int>(DeepNumParameters(num_inputs, hidden_units,
                                            hidden_layers, num_outputs));
}

absl::Status ValidateNetworkWeights(const NetworkWeights& network) {
  if (network.num_inputs < 1) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "network.num_inputs: must be >= 1, got %d", network.num_inputs));
  }
  if (network.hidden_units < 1) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "network.hidden_units: must be >= 1, got %d", network.hidden_units));
  }
  if (network.num_outputs < 1) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "network.num_outputs: must be >= 1, got %d", network.num_outputs));
  }
  if (network.hidden_layers < 1 || network.hidden_layers > 4) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "network.hidden_layers: must be in [1, 4], got %d",
        network.hidden_layers));
  }
  const int64_t expected =
      DeepNumParameters(network.num_inputs, network.hidden_units,
                        network.hidden_layers, network.num_outputs);
  if (network.weights.size() != expected) {
    std::string shape = absl::StrCat(network.num_inputs);
    for (int l = 0; l < network.hidden_layers; ++l) {
      absl::StrAppend(&shape, "-", network.hidden_units);
    }
    absl::StrAppend(&shape, "-", network.num_outputs);
    return absl::InvalidArgumentError(
        absl::StrFormat("network.weights: size must be %d for %s, got %d",
                        expected, shape, network.weights.size()));
  }
  for (Eigen::Index i = 0; i < network.weights.size(); ++i) {
    if (!std::isfinite(network.weights(i))) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "network.weights[%d]: must be finite, got %g", i,
          network.weights(i)));
    }
  }
  return absl::OkStatus();
}

void EvaluateNetwork(const NetworkWeights& network,
                     const Eigen::Ref<const MatrixXd>& scaled_inputs,
                     MatrixXd* scaled_outputs) {
  if (network.hidden_layers > 1) {
    DeepMlp<double> net(network.num_inputs, network.hidden_units,
                        network.hidden_layers, network.num_outputs);
    net.SetParameters(network.weights);
    const Eigen::Index n = scaled_inputs.cols();
    // The trainer's form: inputs with a last row of ones.
    MatrixXd augmented(network.num_inputs + 1, n);
    augmented.topRows(network.num_inputs) = scaled_inputs;
    augmented.row(network.num_inputs).setOnes();
    DeepMlp<double>::Workspace ws(net,
                                  std::max<int>(1, static_cast<int>(n)));
    net.Forward(augmented, &ws);
    *scaled_outputs = ws.output.leftCols(scaled_inputs.cols());
    return;
  }
  MatrixXd hidden(network.hidden_units + 1, scaled_inputs.cols());
  scaled_outputs->resize(network.num_outputs, scaled_inputs.cols());
  MlpForwardKernel<double>(network.weights.data(), network.num_inputs,
                           network.hidden_units, network.num_outputs,
                           scaled_inputs, hidden, *scaled_outputs);
}

void NetworkJacobian(const NetworkWeights& network,
                     const Eigen::Ref<const VectorXd>& scaled_input,
                     MatrixXd* jacobian) {
  if (network.hidden_layers > 1) {
    DeepJacobian(network, scaled_input, jacobian);
    return;
  }
  const int h = network.hidden_units;
  const int n = network.num_inputs;
  const int o = network.num_outputs;
  const double* p = network.weights.data();
  const Eigen::Map<const MatrixXd> w1(p, h, n);
  const Eigen::Map<const VectorXd> b1(p + h * n, h);
  const Eigen::Map<const MatrixXd> w2(p + h * n + h, o, h);
  MatrixXd hidden = w1 * scaled_input + b1;
  TanhInPlace<double>(hidden);
  const VectorXd slope = 1.0 - hidden.col(0).array().square();
  *jacobian = w2 * slope.asDiagonal() * w1;
}

}  // namespace roboemu

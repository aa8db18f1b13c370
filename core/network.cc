#include "core/network.h"

#include <cmath>
#include <cstdint>
#include <string>

#include "absl/strings/str_format.h"
#include "core/mlp.h"

namespace roboemu {

int NumNetworkParameters(int num_inputs, int hidden_units, int num_outputs) {
  return MlpNumParameters(num_inputs, hidden_units, num_outputs);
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
  const int64_t expected =
      static_cast<int64_t>(network.hidden_units) * network.num_inputs +
      network.hidden_units +
      static_cast<int64_t>(network.num_outputs) * network.hidden_units +
      network.num_outputs;
  if (network.weights.size() != expected) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "network.weights: size must be %d for %d-%d-%d, got %d", expected,
        network.num_inputs, network.hidden_units, network.num_outputs,
        network.weights.size()));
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
  MatrixXd hidden(network.hidden_units + 1, scaled_inputs.cols());
  scaled_outputs->resize(network.num_outputs, scaled_inputs.cols());
  MlpForwardKernel<double>(network.weights.data(), network.num_inputs,
                           network.hidden_units, network.num_outputs,
                           scaled_inputs, hidden, *scaled_outputs);
}

void NetworkJacobian(const NetworkWeights& network,
                     const Eigen::Ref<const VectorXd>& scaled_input,
                     MatrixXd* jacobian) {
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

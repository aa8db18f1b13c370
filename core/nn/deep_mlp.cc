#include "core/nn/deep_mlp.h"

#include <cmath>

namespace roboemu {
namespace {

// Nguyen-Widrow for one hidden layer (see InitialNetworkWeights) into
// `layer`, the rows x (fan_in + 1) matrix [W b].
void InitialHiddenLayer(int fan_in, double hidden_scale, Rng& rng,
                        Eigen::Ref<MatrixXd> layer) {
  const int h = static_cast<int>(layer.rows());
  auto w = layer.leftCols(fan_in);
  auto b = layer.col(fan_in);
  const double beta =
      0.7 * std::pow(static_cast<double>(h), 1.0 / static_cast<double>(fan_in));
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < fan_in; ++i) w(j, i) = Uniform(rng, -1.0, 1.0);
    const double norm = w.row(j).norm();
    if (norm > 0.0) w.row(j) *= beta / norm;
    b(j) = Uniform(rng, -beta, beta);
  }
  layer *= hidden_scale;
}

}  // namespace

int64_t DeepNumParameters(int num_inputs, int hidden_units, int hidden_layers,
                          int num_outputs) {
  const int64_t h = hidden_units;
  return h * (num_inputs + 1) + (hidden_layers - 1) * h * (h + 1) +
         int64_t{num_outputs} * (h + 1);
}

VectorXd InitialNetworkWeights(int num_inputs, int hidden_units,
                               int hidden_layers, int num_outputs,
                               double hidden_scale, double output_range,
                               Rng& rng) {
  VectorXd params(
      DeepNumParameters(num_inputs, hidden_units, hidden_layers, num_outputs));
  const int h = hidden_units;
  Eigen::Index offset = 0;
  for (int l = 0; l < hidden_layers; ++l) {
    const int fan_in = l == 0 ? num_inputs : h;
    Eigen::Map<MatrixXd> layer(params.data() + offset, h, fan_in + 1);
    InitialHiddenLayer(fan_in, hidden_scale, rng, layer);
    offset += layer.size();
  }
  for (Eigen::Index k = offset; k < params.size(); ++k) {
    params(k) = Uniform(rng, -output_range, output_range);
  }
  return params;
}

}  // namespace roboemu

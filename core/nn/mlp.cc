#include "core/nn/mlp.h"

#include <cmath>

namespace roboemu {

VectorXd InitialMlpWeights(int num_inputs, int hidden_units, int num_outputs,
                           double hidden_scale, double output_range, Rng& rng) {
  VectorXd params(MlpNumParameters(num_inputs, hidden_units, num_outputs));
  const int h = hidden_units;
  Eigen::Map<MatrixXd> w1(params.data(), h, num_inputs);
  Eigen::Map<VectorXd> b1(params.data() + h * num_inputs, h);
  // Nguyen & Widrow (1990): spread the hidden units' active regions over
  // the [-1, 1] input cube.
  const double beta = 0.7 * std::pow(static_cast<double>(h),
                                     1.0 / static_cast<double>(num_inputs));
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < num_inputs; ++i) w1(j, i) = Uniform(rng, -1.0, 1.0);
    const double norm = w1.row(j).norm();
    if (norm > 0.0) w1.row(j) *= beta / norm;
    b1(j) = Uniform(rng, -beta, beta);
  }
  w1 *= hidden_scale;
  b1 *= hidden_scale;
  for (int k = h * num_inputs + h; k < params.size(); ++k) {
    params(k) = Uniform(rng, -output_range, output_range);
  }
  return params;
}

}  // namespace roboemu

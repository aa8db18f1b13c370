// Double-precision evaluation of a trained network (docs/model.md §6) for
// queries.
//
// A NetworkWeights is the saved form of a trained network:
// hidden_layers tanh hidden layers, a linear output layer, biases on all. These
// functions are pure: they use no member or global scratch space, so any
// number of threads may evaluate one published network concurrently.
#ifndef ROBOEMU_CORE_NN_NETWORK_H_
#define ROBOEMU_CORE_NN_NETWORK_H_

#include "absl/status/status.h"
#include "core/base/eigen.h"

namespace roboemu {

// Parameters of a trained network, in double whatever the training
// precision. Layout of `weights` (column-major blocks, layer by layer):
// W1 (hidden x inputs), b1 (hidden), W2 (hidden x hidden), b2 (hidden), ...,
// Wout (outputs x hidden), bout (outputs). With one hidden layer that is
// W1 b1 W2 b2 with W2 the output layer. Each [W b] pair is itself one
// column-major (rows x (cols + 1)) matrix.
struct NetworkWeights {
  int num_inputs = 0;
  int hidden_units = 0;
  int num_outputs = 0;
  int hidden_layers = 1;
  VectorXd weights;
};

// Returns the number of parameters of a network with these sizes: with one
// hidden layer hidden*inputs + hidden + outputs*hidden + outputs, and
// hidden*(hidden + 1) more per extra hidden layer.
int NumNetworkParameters(int num_inputs, int hidden_units, int num_outputs,
                         int hidden_layers = 1);

// Returns OK if the sizes are positive, hidden_layers is in [1, 4],
// weights.size() matches them and every weight is finite; else
// InvalidArgument naming the field, e.g.
// "network.weights: size must be 3034 for 3-40-34, got 12".
absl::Status ValidateNetworkWeights(const NetworkWeights& network);

// Evaluates the network on P scaled input columns (num_inputs x P) and
// replaces *scaled_outputs with num_outputs x P scaled outputs. `network`
// must be valid (ValidateNetworkWeights).
//
// A column's outputs depend on that column alone: they have the same bits
// whatever the number of columns, their order and their values. Every
// coefficient is one fixed chain of multiply-adds of the SIMD kernels of
// core/nn/panel_kernels.h, and every tanh the packet path. With one hidden
// layer those are exactly the chains of the forward half of the trainer's
// gradient pass (Mlp<double>::Gradient), and with more the hidden layers'
// chains of DeepMlp<double>. Mlp::Forward (Eigen's products, whose
// summation order depends on the batch) and DeepMlp's output layer (a dot
// product per output) sum in other orders: EvaluateNetwork equals them
// only up to rounding (a few ulps).
void EvaluateNetwork(const NetworkWeights& network,
                     const Eigen::Ref<const MatrixXd>& scaled_inputs,
                     MatrixXd* scaled_outputs);

// Replaces *jacobian with d output / d input at one scaled input column:
// num_outputs x num_inputs, W2 diag(1 - h^2) W1 (one hidden layer), in
// general W_out diag(1 - h_L^2) W_L ... diag(1 - h_1^2) W_1.
void NetworkJacobian(const NetworkWeights& network,
                     const Eigen::Ref<const VectorXd>& scaled_input,
                     MatrixXd* jacobian);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_NN_NETWORK_H_

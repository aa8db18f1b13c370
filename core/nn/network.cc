#include "core/nn/network.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/nn/deep_mlp.h"
#include "core/nn/mlp.h"
#include "core/nn/panel_kernels.h"

namespace roboemu {
namespace {

// NetworkJacobian for hidden_layers > 1, by the chain rule
// J = W_out D_L W_L ... D_1 W_1 with D_l = diag(1 - h_l^2), multiplied from
// the narrow end: from the left (a row per output) when there are fewer
// outputs than inputs, as for a per-sensor emulator (one reading, 96 x 96
// middle layers: o h^2 multiply-adds rather than h^2 n), else from the
// right.
void DeepJacobian(const NetworkWeights& network,
                  const Eigen::Ref<const VectorXd>& scaled_input,
                  MatrixXd* jacobian) {
  const int h = network.hidden_units;
  const int layers = network.hidden_layers;
  std::vector<Eigen::Map<const MatrixXd>> w;
  std::vector<VectorXd> slopes;
  w.reserve(layers);
  slopes.reserve(layers);
  const double* p = network.weights.data();
  VectorXd activation = scaled_input;
  for (int l = 0; l < layers; ++l) {
    const int fan_in = l == 0 ? network.num_inputs : h;
    w.emplace_back(p, h, fan_in);
    const Eigen::Map<const VectorXd> b(p + int64_t{h} * fan_in, h);
    MatrixXd pre = w.back() * activation + b;
    TanhInPlace<double>(pre);
    activation = pre.col(0);
    slopes.push_back(1.0 - activation.array().square());
    p += int64_t{h} * (fan_in + 1);
  }
  const Eigen::Map<const MatrixXd> w_out(p, network.num_outputs, h);
  if (network.num_outputs < network.num_inputs) {
    MatrixXd rows = w_out;
    for (int l = layers - 1; l >= 0; --l) {
      rows = (rows * slopes[l].asDiagonal()) * w[l];
    }
    *jacobian = std::move(rows);
    return;
  }
  MatrixXd chain = slopes[0].asDiagonal() * w[0];
  for (int l = 1; l < layers; ++l) {
    chain = slopes[l].asDiagonal() * (w[l] * chain);
  }
  *jacobian = w_out * chain;
}

// EvaluateNetwork's kernel: every layer's [W b] copied into a panel whose
// rows are padded to whole SIMD packets (zero padding), then each block of
// columns runs through panel_internal's kernels layer by layer. Every
// coefficient is one multiply-add chain in a lane fixed by its unit, and
// tanh is the packet path on every unit, so a column's bits depend on that
// column alone; for one hidden layer the chains are those of
// Mlp<double>'s gradient pass (the same panels, the same kernels).
class ColumnwiseNetwork {
 public:
  explicit ColumnwiseNetwork(const NetworkWeights& network)
      : num_inputs_(network.num_inputs),
        hidden_units_(network.hidden_units),
        hidden_ld_(panel_internal::RoundUp(network.hidden_units + 1, kLanes)) {
    const double* params = network.weights.data();
    for (int l = 0; l <= network.hidden_layers; ++l) {
      Layer layer;
      layer.rows = l == network.hidden_layers ? network.num_outputs
                                              : network.hidden_units;
      layer.rows_pad = panel_internal::RoundUp(layer.rows, kLanes);
      layer.depth = (l == 0 ? network.num_inputs : network.hidden_units) + 1;
      layer.panel = VectorXd::Zero(int64_t{layer.rows_pad} * layer.depth);
      Eigen::Map<MatrixXd, 0, Eigen::OuterStride<>>(
          layer.panel.data(), layer.rows, layer.depth,
          Eigen::OuterStride<>(layer.rows_pad)) =
          Eigen::Map<const MatrixXd>(params, layer.rows, layer.depth);
      params += int64_t{layer.rows} * layer.depth;
      layers_.push_back(std::move(layer));
    }
  }

  // Replaces *outputs with the outputs on every column of `inputs`.
  void Evaluate(const Eigen::Ref<const MatrixXd>& inputs,
                MatrixXd* outputs) const {
    namespace ei = Eigen::internal;
    using P = panel_internal::Packet<double>;
    const Layer& top = layers_.back();
    const int n = static_cast<int>(inputs.cols());
    outputs->resize(top.rows, n);
    // Columns per block: any count gives the same bits; this keeps the
    // scratch near 512 KB.
    const int block =
        std::clamp(n, 1, std::clamp((1 << 16) / hidden_ld_, 8, 256));
    MatrixXd x(num_inputs_ + 1, block);
    x.row(num_inputs_).setOnes();
    VectorXd hidden[2] = {VectorXd(int64_t{hidden_ld_} * block),
                          VectorXd(int64_t{hidden_ld_} * block)};
    MatrixXd out(top.rows_pad, block);
    double* out_data = out.data();
    const int ld_out = top.rows_pad;
    auto store = [out_data, ld_out](int v, int p, const P& acc) {
      ei::pstoreu(out_data + int64_t{p} * ld_out + v * kLanes, acc);
    };
    for (int first = 0; first < n; first += block) {
      const int m = std::min(block, n - first);
      x.topLeftCorner(num_inputs_, m) = inputs.middleCols(first, m);
      const double* in = x.data();
      int ld_in = num_inputs_ + 1;
      for (size_t l = 0; l + 1 < layers_.size(); ++l) {
        double* h = hidden[l % 2].data();
        panel_internal::TanhLayer<double>(
            layers_[l].panel.data(), layers_[l].rows_pad, layers_[l].depth, in,
            ld_in, m, hidden_units_, h, hidden_ld_);
        in = h;
        ld_in = hidden_ld_;
      }
      panel_internal::Panel<double>(top.panel.data(), top.rows_pad, top.depth,
                                    in, ld_in, m, top.rows_pad / kLanes, store);
      outputs->middleCols(first, m) = out.topLeftCorner(top.rows, m);
    }
  }

 private:
  static constexpr int kLanes = panel_internal::kPacketSize<double>;

  // One layer's [W b]: rows x depth (= inputs + 1), stored with its rows
  // padded to rows_pad.
  struct Layer {
    int rows = 0;
    int rows_pad = 0;
    int depth = 0;
    VectorXd panel;
  };

  // Constant after construction.
  int num_inputs_;
  int hidden_units_;
  int hidden_ld_;  // rows of a hidden activation block: units, ones, padding
  std::vector<Layer> layers_;
};

}  // namespace

int NumNetworkParameters(int num_inputs, int hidden_units, int num_outputs,
                         int hidden_layers) {
  if (hidden_layers == 1) {
    return MlpNumParameters(num_inputs, hidden_units, num_outputs);
  }
  return static_cast<int>(
      DeepNumParameters(num_inputs, hidden_units, hidden_layers, num_outputs));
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
    return absl::InvalidArgumentError(
        absl::StrFormat("network.hidden_layers: must be in [1, 4], got %d",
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
      return absl::InvalidArgumentError(
          absl::StrFormat("network.weights[%d]: must be finite, got %g", i,
                          network.weights(i)));
    }
  }
  return absl::OkStatus();
}

void EvaluateNetwork(const NetworkWeights& network,
                     const Eigen::Ref<const MatrixXd>& scaled_inputs,
                     MatrixXd* scaled_outputs) {
  const ColumnwiseNetwork columnwise(network);
  columnwise.Evaluate(scaled_inputs, scaled_outputs);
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

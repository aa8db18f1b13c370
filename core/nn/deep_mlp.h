// Networks with more than one tanh hidden layer, in float or double.
//
// Shape: num_inputs -> hidden_layers x hidden_units (tanh) -> num_outputs
// (linear). All parameters live in one vector with the NetworkWeights layout
// (core/nn/network.h): layer by layer, [W_l b_l] as one column-major
// rows x (cols + 1) matrix. Patterns are columns; every activation carries
// a last row of ones, so each layer is one product:
//   H_1 = tanh([W_1 b_1] [X; 1]),  H_l = tanh([W_l b_l] [H_{l-1}; 1]),
//   Y = [W_out b_out] [H_L; 1],  Err = Y - D,
//   [dW_out db_out] = Err [H_L; 1]^T,  Delta_L = (W_out^T Err) .* (1 - H_L.^2),
//   [dW_l db_l] = Delta_l [H_{l-1}; 1]^T,
//   Delta_{l-1} = (W_l^T Delta_l) .* (1 - H_{l-1}.^2),
// with E = 1/2 sum Err^2 summed over the patterns (eq. 3.1).
//
// The products run as the register-blocked kernels of
// core/nn/panel_kernels.h on pattern-major scratch whose unit dimension is
// padded to whole SIMD packets (zero padding), each fused with what follows
// it: tanh in the epilogue of a hidden layer's product, the tanh slope
// 1 - H^2 in the epilogue of the back-propagation, so no pass re-reads an
// activation block. The kernels read the weights from padded copies (and
// W_l^T for the back-propagation) that SetParameters() makes: once per
// weight change, i.e. once per minibatch, never per chunk. The output layer
// is one dot product per output and pattern over the padded [H_L; 1]
// (outputs are few: 1 per sensor). Every coefficient is one fixed chain of
// multiply-adds, so a pattern's results do not depend on its chunk's size
// or its position in it. Nothing allocates after construction.
//
// The one-hidden-layer networks of the trainer use Mlp (core/nn/mlp.h);
// DeepMlp accepts hidden_layers = 1 too (tests compare the two to
// rounding). Both serve BatchGradient (core/nn/batch_gradient.h).
//
// Thread-safety: a DeepMlp is thread-compatible; its const methods may run
// concurrently as long as each thread passes its own Workspace.
#ifndef ROBOEMU_CORE_NN_DEEP_MLP_H_
#define ROBOEMU_CORE_NN_DEEP_MLP_H_

#include <algorithm>
#include <cassert>
#include <vector>

#include "core/base/eigen.h"
#include "core/base/random.h"
#include "core/nn/fast_tanh.h"
#include "core/nn/mlp.h"
#include "core/nn/panel_kernels.h"

namespace roboemu {

// Returns the number of parameters: the sum over layers of
// rows * (cols + 1). hidden_layers = 1 gives MlpNumParameters.
int64_t DeepNumParameters(int num_inputs, int hidden_units, int hidden_layers,
                          int num_outputs);

// Returns initial parameters (NetworkWeights layout) drawn from `rng`, for
// inputs scaled to [-1, 1]. Rule: every hidden layer l is initialised as in
// InitialMlpWeights (Nguyen-Widrow 1990: for each unit in turn, its input
// weights uniform in [-1, 1] rescaled to norm beta_l = 0.7 *
// hidden^(1/fan_in_l), then its bias uniform in [-beta_l, beta_l]; the whole
// layer times hidden_scale), where fan_in is num_inputs for the first layer
// and hidden_units for the others (whose inputs, tanh outputs, are in
// [-1, 1] too); so no unit of any layer starts saturated. Then the output
// layer, W_out (column-major) then b_out, uniform in
// [-output_range, output_range]. Layers are drawn in order, first to last;
// with hidden_layers = 1 the result is InitialMlpWeights' bit for bit.
VectorXd InitialNetworkWeights(int num_inputs, int hidden_units,
                               int hidden_layers, int num_outputs,
                               double hidden_scale, double output_range,
                               Rng& rng);

template <typename ScalarType>
class DeepMlp {
 public:
  using Scalar = ScalarType;
  using Matrix = MatrixX<Scalar>;
  using Vector = VectorX<Scalar>;
  using MatrixMap = Eigen::Map<Matrix>;
  using ConstMatrixMap = Eigen::Map<const Matrix>;
  using StridedMap = Eigen::Map<Matrix, 0, Eigen::OuterStride<>>;
  static constexpr int kPacket = panel_internal::kPacketSize<Scalar>;

  // Scratch space for passes over at most max_patterns patterns. One per
  // ParallelFor slot; never shared by concurrent passes. Padding rows are
  // zero and stay zero.
  struct Workspace {
    Workspace() = default;
    Workspace(const DeepMlp& net, int max_patterns)
        : hidden(net.hidden_layers(),
                 Vector::Zero(Eigen::Index{net.padded_hidden_ld()} *
                              max_patterns)),
          output(net.num_outputs(), max_patterns),
          delta(Vector::Zero(Eigen::Index{net.padded_hidden()} * max_patterns)),
          delta_next(delta),
          packed_gradient(Vector::Zero(net.packed_gradient_size())) {}
    int max_patterns() const { return static_cast<int>(output.cols()); }

    // Per hidden layer: padded_hidden_ld() x n, [H_l; 1; zeros].
    std::vector<Vector> hidden;
    Matrix output;           // Y, then the errors Y - D
    Vector delta;            // padded_hidden() x n: Delta of one layer
    Vector delta_next;       // and of the layer below it
    Vector packed_gradient;  // Gradient()'s packed result
  };

  // A network with all parameters zero. Sizes must be >= 1.
  DeepMlp(int num_inputs, int hidden_units, int hidden_layers, int num_outputs)
      : num_inputs_(num_inputs),
        hidden_units_(hidden_units),
        hidden_layers_(hidden_layers),
        num_outputs_(num_outputs) {
    assert(num_inputs >= 1 && hidden_units >= 1 && hidden_layers >= 1 &&
           num_outputs >= 1);
    int offset = 0;
    int packed = 0;
    for (int l = 0; l <= hidden_layers_; ++l) {
      offsets_.push_back(offset);
      packed_offsets_.push_back(packed);
      offset += LayerRows(l) * (LayerCols(l) + 1);
      packed += l == hidden_layers_ ? padded_hidden_ld() * num_outputs_
                                    : padded_hidden() * (LayerCols(l) + 1);
      if (l < hidden_layers_) {
        w_pad_.push_back(Vector::Zero(padded_hidden() * (LayerCols(l) + 1)));
        wt_pad_.push_back(
            Vector::Zero(l == 0 ? 0 : padded_hidden() * hidden_units_));
      }
    }
    packed_gradient_size_ = packed;
    wout_t_pad_ = Vector::Zero(padded_hidden_ld() * num_outputs_);
    params_ = Vector::Zero(offset);
  }

  int num_inputs() const { return num_inputs_; }
  int hidden_units() const { return hidden_units_; }
  int hidden_layers() const { return hidden_layers_; }
  int num_outputs() const { return num_outputs_; }
  int num_parameters() const { return static_cast<int>(params_.size()); }
  // Parameters [0, this) belong to the hidden layers, the rest to the output.
  int num_hidden_layer_parameters() const { return offsets_[hidden_layers_]; }

  // Layer l in [0, hidden_layers()]; hidden_layers() is the output layer.
  int LayerRows(int l) const {
    return l == hidden_layers_ ? num_outputs_ : hidden_units_;
  }
  int LayerCols(int l) const { return l == 0 ? num_inputs_ : hidden_units_; }
  int layer_offset(int l) const { return offsets_[l]; }

  // Hidden units, and hidden units plus the ones row, rounded up to whole
  // SIMD packets: the row counts of Delta and of [H_l; 1] in the scratch.
  int padded_hidden() const {
    return panel_internal::RoundUp(hidden_units_, kPacket);
  }
  int padded_hidden_ld() const {
    return panel_internal::RoundUp(hidden_units_ + 1, kPacket);
  }

  const Vector& parameters() const { return params_; }
  // Copies (and rounds, for float) double parameters in and packs them for
  // the kernels; no allocation.
  void SetParameters(const Eigen::Ref<const VectorXd>& params) {
    assert(params.size() == params_.size());
    params_ = params.template cast<Scalar>();
    Pack();
  }

  // Forward pass over augmented inputs ((num_inputs + 1) x n, last row
  // ones; n <= ws->max_patterns()): fills the first n columns of
  // ws->hidden and ws->output.
  void Forward(const Eigen::Ref<const Matrix>& inputs, Workspace* ws) const {
    const int n = static_cast<int>(inputs.cols());
    assert(n <= ws->max_patterns());
    assert(inputs.rows() == num_inputs_ + 1);
    const int ldh = padded_hidden_ld();
    const Scalar* in = inputs.data();
    int ld_in = InputStride(inputs);
    for (int l = 0; l < hidden_layers_; ++l) {
      Scalar* out = ws->hidden[l].data();
      panel_internal::TanhLayer<Scalar>(w_pad_[l].data(), padded_hidden(),
                                        LayerCols(l) + 1, in, ld_in, n,
                                        hidden_units_, out, ldh);
      in = out;
      ld_in = ldh;
    }
    OutputLayer(in, n, ws->output.data());
  }

  // Returns E summed over the n patterns, forward only; leaves Y - D in
  // ws->output's first n columns.
  double Error(const Eigen::Ref<const Matrix>& inputs,
               const Eigen::Ref<const Matrix>& targets, Workspace* ws) const {
    const int n = static_cast<int>(inputs.cols());
    Forward(inputs, ws);
    auto err = ws->output.leftCols(n);
    err -= targets;
    return 0.5 * static_cast<double>(err.squaredNorm());
  }

  // BatchGradient's chunk interface (see Mlp). SetParameters() already
  // packed the weights, so a PackedWeights holds nothing.
  struct PackedWeights {
    PackedWeights() = default;
    explicit PackedWeights(const DeepMlp&) {}
  };
  void PackWeights(PackedWeights*) const {}
  // Per hidden layer l, [dW_l db_l] as padded_hidden() x (LayerCols(l) + 1);
  // then [dW_out db_out]^T as padded_hidden_ld() x outputs; column-major,
  // zero padding rows. Packed gradients add up like gradients.
  int packed_gradient_size() const { return packed_gradient_size_; }

  // Returns E summed over the n patterns and writes the packed dE/dw summed
  // over them to `packed_gradient`. `inputs` must be augmented
  // ((num_inputs + 1) x n, last row ones).
  double GradientPacked(const Eigen::Ref<const Matrix>& inputs,
                        const Eigen::Ref<const Matrix>& targets,
                        const PackedWeights&, Workspace* ws,
                        Scalar* packed_gradient) const {
    namespace mi = panel_internal;
    const int n = static_cast<int>(inputs.cols());
    const double e = Error(inputs, targets, ws);
    const int hp = padded_hidden();
    const int ldh = padded_hidden_ld();
    const int o = num_outputs_;
    const int top = hidden_layers_;
    const Scalar* err = ws->output.data();
    // [dW_out db_out]^T = [H_L; 1] Err^T, vectorised over the units.
    mi::Reduce<Scalar>(ws->hidden[top - 1].data(), ldh, err, o, n,
                       ldh / kPacket, o, packed_gradient + packed_offsets_[top],
                       ldh);
    // Delta_L = (W_out^T Err) .* (1 - H_L.^2); the bias row of W_out^T
    // meets H's ones row, whose slope is 0.
    BackPropagate(wout_t_pad_.data(), ldh, o, err, o, n,
                  ws->hidden[top - 1].data(), ws->delta.data());
    for (int l = top - 1; l >= 0; --l) {
      const Scalar* below = l == 0 ? inputs.data() : ws->hidden[l - 1].data();
      const int ld_below = l == 0 ? InputStride(inputs) : ldh;
      mi::Reduce<Scalar>(ws->delta.data(), hp, below, ld_below, n, hp / kPacket,
                         LayerCols(l) + 1, packed_gradient + packed_offsets_[l],
                         hp);
      if (l == 0) break;
      BackPropagate(wt_pad_[l].data(), hp, hidden_units_, ws->delta.data(), hp,
                    n, ws->hidden[l - 1].data(), ws->delta_next.data());
      ws->delta.swap(ws->delta_next);  // swaps buffers, copies nothing
    }
    return e;
  }

  // Writes the packed gradient `packed` (packed_gradient_size() values, in
  // Scalar or double) to `gradient` (num_parameters() values, NetworkWeights
  // layout, same type).
  template <typename T>
  void UnpackGradient(const T* packed, T* gradient) const {
    using MapT = Eigen::Map<MatrixX<T>>;
    using ConstStridedMapT =
        Eigen::Map<const MatrixX<T>, 0, Eigen::OuterStride<>>;
    const int h = hidden_units_;
    for (int l = 0; l < hidden_layers_; ++l) {
      MapT(gradient + offsets_[l], h, LayerCols(l) + 1) =
          ConstStridedMapT(packed + packed_offsets_[l], h, LayerCols(l) + 1,
                           Eigen::OuterStride<>(padded_hidden()));
    }
    MapT(gradient + offsets_[hidden_layers_], num_outputs_, h + 1) =
        ConstStridedMapT(packed + packed_offsets_[hidden_layers_], h + 1,
                         num_outputs_, Eigen::OuterStride<>(padded_hidden_ld()))
            .transpose();
  }

  // Returns E summed over the n patterns and writes dE/dw summed over them
  // to `gradient` (num_parameters() values). `inputs` must be augmented.
  double Gradient(const Eigen::Ref<const Matrix>& inputs,
                  const Eigen::Ref<const Matrix>& targets, Workspace* ws,
                  Scalar* gradient) const {
    const double e = GradientPacked(inputs, targets, PackedWeights(), ws,
                                    ws->packed_gradient.data());
    UnpackGradient(ws->packed_gradient.data(), gradient);
    return e;
  }

 private:
  // Column stride of an inputs block (any value is valid for one column).
  int InputStride(const Eigen::Ref<const Matrix>& inputs) const {
    return inputs.cols() == 1 ? num_inputs_ + 1
                              : static_cast<int>(inputs.outerStride());
  }

  // Copies params_ into the kernels' padded panels (padding stays zero).
  void Pack() {
    const int h = hidden_units_;
    for (int l = 0; l < hidden_layers_; ++l) {
      const ConstMatrixMap layer(params_.data() + offsets_[l], h,
                                 LayerCols(l) + 1);
      StridedMap(w_pad_[l].data(), h, LayerCols(l) + 1,
                 Eigen::OuterStride<>(padded_hidden())) = layer;
      if (l > 0) {
        StridedMap(wt_pad_[l].data(), h, h,
                   Eigen::OuterStride<>(padded_hidden())) =
            layer.leftCols(h).transpose();
      }
    }
    StridedMap(wout_t_pad_.data(), h + 1, num_outputs_,
               Eigen::OuterStride<>(padded_hidden_ld())) =
        ConstMatrixMap(params_.data() + offsets_[hidden_layers_], num_outputs_,
                       h + 1)
            .transpose();
  }

  // Y (outputs x n, column stride outputs) = [W_out b_out] [H_L; 1]: for
  // each output and pattern one dot product over the padded units, PB
  // patterns at a time so the multiply-add chains overlap.
  template <int PB>
  void OutputBlock(const Scalar* h, int p0, Scalar* y) const {
    namespace ei = Eigen::internal;
    using P = panel_internal::Packet<Scalar>;
    const int ldh = padded_hidden_ld();
    const int packets = ldh / kPacket;
    for (int o = 0; o < num_outputs_; ++o) {
      const Scalar* w = wout_t_pad_.data() + Eigen::Index{o} * ldh;
      P acc[PB];
      for (int q = 0; q < PB; ++q) acc[q] = ei::pset1<P>(Scalar(0));
      for (int v = 0; v < packets; ++v) {
        const P wv = ei::ploadu<P>(w + v * kPacket);
        for (int q = 0; q < PB; ++q) {
          acc[q] = ei::pmadd(
              wv, ei::ploadu<P>(h + Eigen::Index{p0 + q} * ldh + v * kPacket),
              acc[q]);
        }
      }
      for (int q = 0; q < PB; ++q) {
        y[Eigen::Index{p0 + q} * num_outputs_ + o] = ei::predux(acc[q]);
      }
    }
  }
  void OutputLayer(const Scalar* h, int n, Scalar* y) const {
    constexpr int kBlock = 4;
    int p = 0;
    for (; p + kBlock <= n; p += kBlock) OutputBlock<kBlock>(h, p, y);
    for (; p < n; ++p) OutputBlock<1>(h, p, y);
  }

  // delta (padded_hidden() x n) = (A B) .* (1 - H.^2) over the padded
  // units, A padded_hidden() x kdim (leading dimension lda), B kdim x n
  // (column stride ldb), H the layer's padded activations.
  void BackPropagate(const Scalar* a, int lda, int kdim, const Scalar* b,
                     int ldb, int n, const Scalar* hidden,
                     Scalar* delta) const {
    namespace ei = Eigen::internal;
    using P = panel_internal::Packet<Scalar>;
    const int hp = padded_hidden();
    const int ldh = padded_hidden_ld();
    auto slope = [delta, hidden, hp, ldh](int v, int p, const P& acc) {
      const P hv = ei::ploadu<P>(hidden + Eigen::Index{p} * ldh + v * kPacket);
      const P d =
          ei::pmul(acc, ei::psub(ei::pset1<P>(Scalar(1)), ei::pmul(hv, hv)));
      ei::pstoreu(delta + Eigen::Index{p} * hp + v * kPacket, d);
    };
    panel_internal::Panel<Scalar>(a, lda, kdim, b, ldb, n, hp / kPacket, slope);
  }

  // Constant after construction.
  int num_inputs_;
  int hidden_units_;
  int hidden_layers_;
  int num_outputs_;
  std::vector<int> offsets_;         // of [W_l b_l], l in [0, hidden_layers]
  std::vector<int> packed_offsets_;  // of layer l's packed gradient block
  int packed_gradient_size_ = 0;

  Vector params_;
  // SetParameters()'s packing of params_: per hidden layer [W_l b_l] with
  // padded_hidden() rows and (l > 0) W_l^T as padded_hidden() x hidden;
  // [W_out b_out]^T with padded_hidden_ld() rows.
  std::vector<Vector> w_pad_;
  std::vector<Vector> wt_pad_;
  Vector wout_t_pad_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_NN_DEEP_MLP_H_

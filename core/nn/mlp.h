// The emulator network of docs/model.md §6 for training: one tanh hidden layer,
// a linear output layer, a bias on both, in float or double.
//
// All parameters live in ONE contiguous vector with the layout of
// NetworkWeights (core/nn/network.h): W1 (hidden x inputs, column-major), b1
// (hidden), W2 (outputs x hidden, column-major), b2 (outputs). The layer
// matrices are Eigen::Map views into it, so optimisers work on flat vectors.
// Patterns are columns; forward and backward passes over a chunk of patterns
// are a handful of matrix products into a Workspace allocated before
// training starts:
//   H = tanh(W1 X + b1),  Y = W2 H + b2,  Err = Y - D,
//   dE/dW2 = Err H^T,  dE/db2 = sum_p Err,
//   Delta = (W2^T Err) .* (1 - H.^2),  dE/dW1 = Delta X^T,  dE/db1 = sum_p
//   Delta,
// where E is the seed's eq. 3.1, 1/2 sum_k e_k^2, summed over the patterns
// (the trainer scales it). Forward() and Error() (shared with the
// Levenberg-Marquardt Jacobian) run these as Eigen products; Gradient() runs
// them as the register-blocked kernels of core/nn/panel_kernels.h on padded
// scratch (about twice as fast at these thin shapes), so its E agrees with
// Error()'s to rounding, not bit for bit. EvaluateNetwork (core/nn/network.h)
// runs the forward half of Gradient(): its outputs are those of Gradient()
// bit for bit, those of Forward() to rounding.
//
// Thread-safety: an Mlp is thread-compatible; its const methods may run
// concurrently as long as each thread passes its own Workspace.
#ifndef ROBOEMU_CORE_NN_MLP_H_
#define ROBOEMU_CORE_NN_MLP_H_

#include <cassert>
#include <type_traits>

#include "core/base/eigen.h"
#include "core/base/random.h"
#include "core/nn/fast_tanh.h"
#include "core/nn/panel_kernels.h"

namespace roboemu {

// Returns hidden*inputs + hidden + outputs*hidden + outputs.
inline int MlpNumParameters(int num_inputs, int hidden_units, int num_outputs) {
  return hidden_units * num_inputs + hidden_units + num_outputs * hidden_units +
         num_outputs;
}

// Returns initial parameters (NetworkWeights layout) drawn from `rng`.
// Hidden layer: Nguyen-Widrow (1990). For each hidden neuron j in turn, its
// input weights are drawn uniformly in [-1, 1] (input by input) and rescaled
// to Euclidean norm beta = 0.7 * hidden^(1/inputs), then its bias is drawn
// uniformly in [-beta, beta]; every hidden weight and bias is then multiplied
// by `hidden_scale` (> 1 gives sharper initial units). Output layer: W2
// (column-major order) then b2, uniform in [-output_range, output_range].
// Inputs are assumed scaled to [-1, 1] (docs/model.md §6), so no unit starts
// saturated.
VectorXd InitialMlpWeights(int num_inputs, int hidden_units, int num_outputs,
                           double hidden_scale, double output_range, Rng& rng);

// Applies tanh to every coefficient of `m`, over one linear run of memory
// when the columns are contiguous (so only the last few coefficients miss
// the SIMD path, whatever the number of rows).
template <typename Scalar>
void TanhInPlaceContiguous(Eigen::Ref<MatrixX<Scalar>> m) {
  if (m.outerStride() == m.rows()) {
    Eigen::Map<MatrixX<Scalar>> linear(m.data(), m.size(), 1);
    TanhInPlace<Scalar>(linear);
  } else {
    TanhInPlace<Scalar>(m);
  }
}

// The forward kernel of Mlp<Scalar>::Forward (Eigen products). `params` has
// the NetworkWeights layout, in which [W1 b1] and [W2 b2] are contiguous
// column-major matrices, so the biases fold into the products:
//   H = [W1 b1] [X; 1],  Y = [W2 b2] [H; 1].
// `inputs` is num_inputs x n, or (num_inputs + 1) x n with a last row of
// ones ("augmented", the trainer's form: no bias pass at all). `hidden` is
// (hidden_units + 1) x n: its last row is set to ones. `output` is
// num_outputs x n.
template <typename Scalar>
void MlpForwardKernel(const Scalar* params, int num_inputs, int hidden_units,
                      int num_outputs,
                      const Eigen::Ref<const MatrixX<Scalar>>& inputs,
                      Eigen::Ref<MatrixX<Scalar>> hidden,
                      Eigen::Ref<MatrixX<Scalar>> output) {
  using ConstMatrixMap = Eigen::Map<const MatrixX<Scalar>>;
  using ConstVectorMap = Eigen::Map<const VectorX<Scalar>>;
  const int h = hidden_units;
  const int o = num_outputs;
  assert(hidden.rows() == h + 1);
  const Scalar* layer2 = params + h * num_inputs + h;
  if (inputs.rows() == num_inputs + 1) {
    const ConstMatrixMap w1b1(params, h, num_inputs + 1);
    hidden.topRows(h).noalias() = w1b1 * inputs;
  } else {
    const ConstMatrixMap w1(params, h, num_inputs);
    const ConstVectorMap b1(params + h * num_inputs, h);
    hidden.topRows(h).noalias() = w1 * inputs;
    hidden.topRows(h).colwise() += b1;
  }
  TanhInPlaceContiguous<Scalar>(hidden);
  hidden.row(h).setOnes();
  const ConstMatrixMap w2b2(layer2, o, h + 1);
  output.noalias() = w2b2 * hidden;
}

template <typename ScalarType>
class Mlp {
 public:
  using Scalar = ScalarType;
  using Matrix = MatrixX<Scalar>;
  using Vector = VectorX<Scalar>;
  using MatrixMap = Eigen::Map<Matrix>;
  using ConstMatrixMap = Eigen::Map<const Matrix>;
  using VectorMap = Eigen::Map<Vector>;
  using ConstVectorMap = Eigen::Map<const Vector>;
  using StridedMap = Eigen::Map<Matrix, 0, Eigen::OuterStride<>>;
  using ConstStridedMap = Eigen::Map<const Matrix, 0, Eigen::OuterStride<>>;
  static constexpr int kPacket = panel_internal::kPacketSize<Scalar>;

  // Gradient()'s parameters copied into the padded panels its kernels read
  // (see panel_internal; padding zero). PackWeights() fills one; the kernels
  // only read it, so one PackedWeights serves any number of concurrent
  // GradientPacked() passes: a batch packs once per cycle, not per chunk.
  struct PackedWeights {
    PackedWeights() = default;
    explicit PackedWeights(const Mlp& mlp)
        : w1_pad(Vector::Zero(mlp.padded_hidden() * (mlp.num_inputs() + 1))),
          w2_pad(Vector::Zero(mlp.padded_outputs() * (mlp.hidden_units() + 1))),
          w2t_pad(Vector::Zero(mlp.padded_hidden() * mlp.num_outputs())) {}
    Vector w1_pad;   // hidden_rows x (inputs + 1): [W1 b1]
    Vector w2_pad;   // output_rows x (hidden + 1): [W2 b2]
    Vector w2t_pad;  // hidden_rows x outputs: W2^T
  };

  // Scratch space for passes over at most max_patterns patterns. One per
  // chunk (or per thread); never shared by concurrent passes.
  struct Workspace {
    Workspace() = default;
    Workspace(const Mlp& mlp, int max_patterns)
        : hidden(mlp.hidden_units() + 1, max_patterns),
          output(mlp.num_outputs(), max_patterns),
          gradient(mlp.num_parameters()),
          hidden_rows(mlp.padded_hidden()),
          hidden_ld(mlp.padded_hidden_ld()),
          output_rows(mlp.padded_outputs()),
          h_pad(Vector::Zero(Eigen::Index{hidden_ld} * max_patterns)),
          err_pad(Vector::Zero(Eigen::Index{output_rows} * max_patterns)),
          delta_pad(Vector::Zero(Eigen::Index{hidden_rows} * max_patterns)),
          x_aug(
              Vector::Ones(Eigen::Index{mlp.num_inputs() + 1} * max_patterns)),
          weights(mlp),
          packed_gradient(Vector::Zero(mlp.packed_gradient_size())) {}
    int max_patterns() const { return static_cast<int>(hidden.cols()); }

    // Forward() and Error():
    Matrix hidden;    // tanh activations H, then a row of ones
    Matrix output;    // outputs Y, then the errors Y - D after Error()
    Vector gradient;  // dE/dw summed over the pass, NetworkWeights layout

    // Gradient()'s padded pattern-major scratch (see panel_internal): unit
    // dimensions rounded up to whole SIMD packets, padding rows zero.
    int hidden_rows = 0;     // hidden units, padded
    int hidden_ld = 0;       // hidden units + the ones row, padded
    int output_rows = 0;     // outputs, padded
    Vector h_pad;            // hidden_ld x n: H, ones in row `hidden_units`
    Vector err_pad;          // output_rows x n: Y - D
    Vector delta_pad;        // hidden_rows x n: back-propagated Delta
    Vector x_aug;            // (inputs + 1) x n: non-augmented inputs, then 1
    PackedWeights weights;   // Gradient()'s own packing of the parameters
    Vector packed_gradient;  // Gradient()'s packed_gradient_size() result
  };

  // A network with all parameters zero. Sizes must be >= 1.
  Mlp(int num_inputs, int hidden_units, int num_outputs)
      : num_inputs_(num_inputs),
        hidden_units_(hidden_units),
        num_outputs_(num_outputs),
        params_(Vector::Zero(
            MlpNumParameters(num_inputs, hidden_units, num_outputs))) {
    assert(num_inputs >= 1 && hidden_units >= 1 && num_outputs >= 1);
  }

  int num_inputs() const { return num_inputs_; }
  int hidden_units() const { return hidden_units_; }
  int num_outputs() const { return num_outputs_; }
  int num_parameters() const { return static_cast<int>(params_.size()); }

  // Unit counts rounded up to whole SIMD packets, as Gradient()'s kernels
  // store them: hidden units, hidden units plus H's ones row, outputs.
  int padded_hidden() const {
    return panel_internal::RoundUp(hidden_units_, kPacket);
  }
  int padded_hidden_ld() const {
    return panel_internal::RoundUp(hidden_units_ + 1, kPacket);
  }
  int padded_outputs() const {
    return panel_internal::RoundUp(num_outputs_, kPacket);
  }
  // Length of a packed gradient (GradientPacked()): [dW1 db1] as
  // padded_hidden() x (inputs + 1), then [dW2 db2]^T as padded_hidden_ld() x
  // outputs, both column-major with zero padding rows. Packed gradients of
  // several passes add up like the gradients; UnpackGradient() converts.
  int packed_gradient_size() const {
    return padded_hidden() * (num_inputs_ + 1) +
           padded_hidden_ld() * num_outputs_;
  }

  // Offsets of the blocks in the parameter vector.
  int b1_offset() const { return hidden_units_ * num_inputs_; }
  int w2_offset() const { return b1_offset() + hidden_units_; }
  int b2_offset() const { return w2_offset() + num_outputs_ * hidden_units_; }
  // Parameters [0, w2_offset()) are the hidden layer's, the rest the output's.
  int num_hidden_layer_parameters() const { return w2_offset(); }

  Vector& parameters() { return params_; }
  const Vector& parameters() const { return params_; }
  // Copies (and rounds, for float) double parameters in; no allocation.
  void SetParameters(const Eigen::Ref<const VectorXd>& params) {
    assert(params.size() == params_.size());
    params_ = params.template cast<Scalar>();
  }

  ConstMatrixMap w1() const {
    return ConstMatrixMap(params_.data(), hidden_units_, num_inputs_);
  }
  ConstVectorMap b1() const {
    return ConstVectorMap(params_.data() + b1_offset(), hidden_units_);
  }
  ConstMatrixMap w2() const {
    return ConstMatrixMap(params_.data() + w2_offset(), num_outputs_,
                          hidden_units_);
  }
  ConstVectorMap b2() const {
    return ConstVectorMap(params_.data() + b2_offset(), num_outputs_);
  }

  // Forward pass over inputs (num_inputs x n, or augmented with a last row
  // of ones, see MlpForwardKernel; n <= ws->max_patterns()): fills
  // ws->hidden and ws->output's first n columns.
  void Forward(const Eigen::Ref<const Matrix>& inputs, Workspace* ws) const {
    const int n = static_cast<int>(inputs.cols());
    assert(n <= ws->max_patterns());
    MlpForwardKernel<Scalar>(params_.data(), num_inputs_, hidden_units_,
                             num_outputs_, inputs, ws->hidden.leftCols(n),
                             ws->output.leftCols(n));
  }

  // Returns E (eq. 3.1) summed over the n patterns, forward only; leaves the
  // errors Y - D in ws->output's first n columns. Runs Forward(), so E
  // agrees exactly with what Forward()-based code (the Levenberg-Marquardt
  // Jacobian) computes, and with Gradient() to rounding.
  double Error(const Eigen::Ref<const Matrix>& inputs,
               const Eigen::Ref<const Matrix>& targets, Workspace* ws) const {
    const int n = static_cast<int>(inputs.cols());
    Forward(inputs, ws);
    auto err = ws->output.leftCols(n);
    err -= targets;
    return 0.5 * static_cast<double>(err.squaredNorm());
  }

  // Returns E summed over the n patterns and replaces ws->gradient with
  // dE/dw summed over them (back-propagation, see the file comment). With
  // augmented inputs and the ones row of H the bias gradients come out of
  // the weight products.
  double Gradient(const Eigen::Ref<const Matrix>& inputs,
                  const Eigen::Ref<const Matrix>& targets,
                  Workspace* ws) const {
    return Gradient(inputs, targets, ws, ws->gradient.data());
  }

  // As above, but writes the gradient to `gradient` (num_parameters()
  // values) instead of ws->gradient. Runs the panel_internal kernels on the
  // padded scratch of `ws` (leaves ws->hidden and ws->output as they were).
  double Gradient(const Eigen::Ref<const Matrix>& inputs,
                  const Eigen::Ref<const Matrix>& targets, Workspace* ws,
                  Scalar* gradient) const {
    PackWeights(&ws->weights);
    const double e = GradientPacked(inputs, targets, ws->weights, ws,
                                    ws->packed_gradient.data());
    UnpackGradient(ws->packed_gradient.data(), gradient);
    return e;
  }

  // Copies the parameters into *packed (built for this network's shape).
  void PackWeights(PackedWeights* packed) const {
    const int ni = num_inputs_;
    const int h = hidden_units_;
    const int o = num_outputs_;
    StridedMap(packed->w1_pad.data(), h, ni + 1,
               Eigen::OuterStride<>(padded_hidden())) =
        ConstMatrixMap(params_.data(), h, ni + 1);
    StridedMap(packed->w2_pad.data(), o, h + 1,
               Eigen::OuterStride<>(padded_outputs())) =
        ConstMatrixMap(params_.data() + w2_offset(), o, h + 1);
    StridedMap(packed->w2t_pad.data(), h, o,
               Eigen::OuterStride<>(padded_hidden())) = w2().transpose();
  }

  // Gradient() on weights packed beforehand by PackWeights() (of these
  // parameters): returns E and writes the packed gradient
  // (packed_gradient_size() values) to `packed_gradient`. The arithmetic is
  // Gradient()'s, so unpacked it is bit-identical to Gradient()'s result.
  double GradientPacked(const Eigen::Ref<const Matrix>& inputs,
                        const Eigen::Ref<const Matrix>& targets,
                        const PackedWeights& weights, Workspace* ws,
                        Scalar* packed_gradient) const {
    namespace ei = Eigen::internal;
    namespace mi = panel_internal;
    using P = mi::Packet<Scalar>;
    constexpr int L = kPacket;
    const Scalar* x = nullptr;
    int ldx = 0;
    const double e = PaddedForward(inputs, targets, weights, ws, &x, &ldx);
    const int n = static_cast<int>(inputs.cols());
    const int ni = num_inputs_;
    const int o = num_outputs_;
    const int hp = ws->hidden_rows;
    const int ldh = ws->hidden_ld;
    const int op = ws->output_rows;
    const Scalar* hs = ws->h_pad.data();
    const Scalar* err = ws->err_pad.data();
    Scalar* g1 = packed_gradient;
    Scalar* g2t = packed_gradient + hp * (ni + 1);

    // [dW2 db2]^T = [H; 1] Err^T: vectorised over the h + 1 rows, which
    // waste fewer lanes than the outputs.
    mi::Reduce<Scalar>(hs, ldh, err, op, n, ldh / L, o, g2t, ldh);

    // Delta = (W2^T Err) .* (1 - H.^2).
    Scalar* delta = ws->delta_pad.data();
    auto delta_epilogue = [delta, hs, ldh, hp](int v, int p, const P& acc) {
      const P hv = ei::ploadu<P>(hs + Eigen::Index{p} * ldh + v * L);
      const P d =
          ei::pmul(acc, ei::psub(ei::pset1<P>(Scalar(1)), ei::pmul(hv, hv)));
      ei::pstoreu(delta + Eigen::Index{p} * hp + v * L, d);
    };
    mi::Panel<Scalar>(weights.w2t_pad.data(), hp, o, err, op, n, hp / L,
                      delta_epilogue);

    // [dW1 db1] = Delta [X; 1]^T.
    mi::Reduce<Scalar>(delta, hp, x, ldx, n, hp / L, ni + 1, g1, hp);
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
    const int ni = num_inputs_;
    const int h = hidden_units_;
    const int o = num_outputs_;
    const int hp = padded_hidden();
    MapT(gradient, h, ni + 1) =
        ConstStridedMapT(packed, h, ni + 1, Eigen::OuterStride<>(hp));
    MapT(gradient + w2_offset(), o, h + 1) =
        ConstStridedMapT(packed + hp * (ni + 1), h + 1, o,
                         Eigen::OuterStride<>(padded_hidden_ld()))
            .transpose();
  }

 private:
  // The forward half of GradientPacked(): fills ws->h_pad with [H; 1] and
  // ws->err_pad with Y - D (both padded, pattern-major) and returns E;
  // *x_out and *ldx_out get the augmented inputs [X; 1] and their column
  // stride.
  double PaddedForward(const Eigen::Ref<const Matrix>& inputs,
                       const Eigen::Ref<const Matrix>& targets,
                       const PackedWeights& weights, Workspace* ws,
                       const Scalar** x_out, int* ldx_out) const {
    namespace ei = Eigen::internal;
    namespace mi = panel_internal;
    using P = mi::Packet<Scalar>;
    constexpr int L = kPacket;
    const int n = static_cast<int>(inputs.cols());
    assert(n <= ws->max_patterns());
    assert(targets.cols() == n && targets.rows() == num_outputs_);
    const int ni = num_inputs_;
    const int h = hidden_units_;
    const int o = num_outputs_;
    const int hp = ws->hidden_rows;
    const int ldh = ws->hidden_ld;
    const int op = ws->output_rows;
    // Augmented inputs [X; 1] (the trainer's form) are used in place.
    const Scalar* x = inputs.data();
    int ldx = static_cast<int>(inputs.outerStride());
    if (inputs.rows() != ni + 1) {
      assert(inputs.rows() == ni);
      StridedMap(ws->x_aug.data(), ni, n, Eigen::OuterStride<>(ni + 1)) =
          inputs;
      x = ws->x_aug.data();
      ldx = ni + 1;
    }
    if (n == 1) ldx = ni + 1;  // a single column: any stride is valid
    *x_out = x;
    *ldx_out = ldx;
    const Scalar* t = targets.data();
    const int ldt = n == 1 ? o : static_cast<int>(targets.outerStride());

    // [H; 1] = [tanh([W1 b1] [X; 1]); 1].
    Scalar* hs = ws->h_pad.data();
    mi::TanhLayer<Scalar>(weights.w1_pad.data(), hp, ni + 1, x, ldx, n, h, hs,
                          ldh);

    // Err = [W2 b2] [H; 1] - D. The padding lanes of the last packet of
    // outputs are zero in `acc` (zero rows of w2_pad) and in `target`, so
    // they stay zero in Err.
    Scalar* err = ws->err_pad.data();
    auto output_epilogue = [err, t, ldt, o, op](int v, int p, const P& acc) {
      const Scalar* tv = t + Eigen::Index{p} * ldt + v * L;
      // The targets stream from memory once per cycle: ask for them a
      // block of patterns ahead (a prefetch never faults).
      __builtin_prefetch(tv + 16 * Eigen::Index{ldt});
      P target;
      if (v * L + L <= o) {
        target = ei::ploadu<P>(tv);
      } else {
        target = mi::LoadPartial<Scalar>(tv, o - v * L);
      }
      ei::pstoreu(err + Eigen::Index{p} * op + v * L, ei::psub(acc, target));
    };
    mi::Panel<Scalar>(weights.w2_pad.data(), op, h + 1, hs, ldh, n, op / L,
                      output_epilogue);

    // E = 1/2 sum Err^2, in a fixed order over four accumulators (one
    // would chain every multiply-add on the previous one's latency).
    const Eigen::Index packets = Eigen::Index{n} * (op / L);
    P sum[4] = {ei::pset1<P>(Scalar(0)), ei::pset1<P>(Scalar(0)),
                ei::pset1<P>(Scalar(0)), ei::pset1<P>(Scalar(0))};
    Eigen::Index i = 0;
    for (; i + 4 <= packets; i += 4) {
      for (int k = 0; k < 4; ++k) {
        const P e = ei::ploadu<P>(err + (i + k) * L);
        sum[k] = ei::pmadd(e, e, sum[k]);
      }
    }
    for (; i < packets; ++i) {
      const P e = ei::ploadu<P>(err + i * L);
      sum[0] = ei::pmadd(e, e, sum[0]);
    }
    const P total =
        ei::padd(ei::padd(sum[0], sum[1]), ei::padd(sum[2], sum[3]));
    return 0.5 * static_cast<double>(ei::predux(total));
  }

  // Constant after construction.
  int num_inputs_;
  int hidden_units_;
  int num_outputs_;

  Vector params_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_NN_MLP_H_

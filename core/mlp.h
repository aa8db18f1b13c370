// The emulator network of SPEC §6 for training: one tanh hidden layer, a
// linear output layer, a bias on both, in float or double.
//
// All parameters live in ONE contiguous vector with the layout of
// NetworkWeights (core/trainer.h): W1 (hidden x inputs, column-major), b1
// (hidden), W2 (outputs x hidden, column-major), b2 (outputs). The layer
// matrices are Eigen::Map views into it, so optimisers work on flat vectors.
// Patterns are columns; forward and backward passes over a chunk of patterns
// are a handful of matrix products into a Workspace allocated before
// training starts:
//   H = tanh(W1 X + b1),  Y = W2 H + b2,  Err = Y - D,
//   dE/dW2 = Err H^T,  dE/db2 = sum_p Err,
//   Delta = (W2^T Err) .* (1 - H.^2),  dE/dW1 = Delta X^T,  dE/db1 = sum_p Delta,
// where E is the seed's eq. 3.1, 1/2 sum_k e_k^2, summed over the patterns
// (the trainer scales it).
//
// Thread-safety: an Mlp is thread-compatible; its const methods may run
// concurrently as long as each thread passes its own Workspace.
#ifndef ROBOEMU_CORE_MLP_H_
#define ROBOEMU_CORE_MLP_H_

#include <cassert>
#include <type_traits>

#include "core/eigen.h"
#include "core/fast_tanh.h"
#include "core/random.h"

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
// Inputs are assumed scaled to [-1, 1] (SPEC §6), so no unit starts saturated.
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

// The forward kernel shared by Mlp<Scalar> and EvaluateNetwork
// (core/network.h), so both give identical outputs in double. `params` has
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


namespace mlp_internal {

// Register-blocked kernels for Mlp::Gradient over one chunk. Every buffer is
// "pattern-major" (one pattern's units contiguous, as Eigen's column-major
// unit x pattern matrices) with its unit dimension padded to a whole number
// of SIMD packets, so each product vectorises over units with no remainder
// and broadcasts the other operand; the padding rows hold zeros and add
// nothing. This avoids Eigen's GEMM packing and zero-filling, which cost
// more than the arithmetic at these thin shapes (K = I + 1 or n = a chunk).
template <typename Scalar>
using Packet = typename Eigen::internal::packet_traits<Scalar>::type;
template <typename Scalar>
constexpr int kPacketSize = Eigen::internal::unpacket_traits<Packet<Scalar>>::size;

inline int RoundUp(int n, int multiple) {
  return (n + multiple - 1) / multiple * multiple;
}

// For patterns p in [p0, p0 + PB) and packets v in [v0, v0 + NV) of rows:
//   epi(v, p, sum_{k < kdim} A(packet v, k) * B(k, p)),
// A column-major with leading dimension lda, B with column stride ldb.
template <typename Scalar, int NV, int PB, typename Epilogue>
inline void PanelBlock(const Scalar* a, int lda, int kdim, const Scalar* b,
                       int ldb, int p0, int v0, Epilogue& epi) {
  namespace ei = Eigen::internal;
  using P = Packet<Scalar>;
  constexpr int L = kPacketSize<Scalar>;
  P acc[NV][PB];
  for (int v = 0; v < NV; ++v) {
    for (int q = 0; q < PB; ++q) acc[v][q] = ei::pset1<P>(Scalar(0));
  }
  const Scalar* bp = b + static_cast<Eigen::Index>(p0) * ldb;
  for (int k = 0; k < kdim; ++k) {
    P av[NV];
    for (int v = 0; v < NV; ++v) {
      av[v] = ei::ploadu<P>(a + static_cast<Eigen::Index>(k) * lda +
                            (v0 + v) * L);
    }
    for (int q = 0; q < PB; ++q) {
      const P bq = ei::pset1<P>(bp[static_cast<Eigen::Index>(q) * ldb + k]);
      for (int v = 0; v < NV; ++v) acc[v][q] = ei::pmadd(av[v], bq, acc[v][q]);
    }
  }
  for (int q = 0; q < PB; ++q) {
    for (int v = 0; v < NV; ++v) epi(v0 + v, p0 + q, acc[v][q]);
  }
}

template <typename Scalar, int PB, typename Epilogue>
inline void PanelColumns(const Scalar* a, int lda, int kdim, const Scalar* b,
                         int ldb, int p0, int packets, Epilogue& epi) {
  int v = 0;
  for (; v + 3 <= packets; v += 3) {
    PanelBlock<Scalar, 3, PB>(a, lda, kdim, b, ldb, p0, v, epi);
  }
  if (packets - v == 2) {
    PanelBlock<Scalar, 2, PB>(a, lda, kdim, b, ldb, p0, v, epi);
  } else if (packets - v == 1) {
    PanelBlock<Scalar, 1, PB>(a, lda, kdim, b, ldb, p0, v, epi);
  }
}

// epi(v, p, (A B)(packet v, p)) for every packet v < packets of the rows and
// every pattern p < n.
template <typename Scalar, typename Epilogue>
void Panel(const Scalar* a, int lda, int kdim, const Scalar* b, int ldb, int n,
           int packets, Epilogue& epi) {
  // 8 patterns x 3 packets = 24 accumulators: fits the 32 AVX-512 registers.
  constexpr int kPb = 8;
  int p = 0;
  for (; p + kPb <= n; p += kPb) {
    PanelColumns<Scalar, kPb>(a, lda, kdim, b, ldb, p, packets, epi);
  }
  for (; p < n; ++p) {
    PanelColumns<Scalar, 1>(a, lda, kdim, b, ldb, p, packets, epi);
  }
}

// out(packet v, c) = sum_{p < n} A(packet v, p) * B(c, p) for packets
// [v0, v0 + NV) and columns [c0, c0 + CB); out has leading dimension ldo.
template <typename Scalar, int NV, int CB>
inline void ReduceBlock(const Scalar* a, int lda, const Scalar* b, int ldb,
                        int n, int v0, int c0, Scalar* out, int ldo) {
  namespace ei = Eigen::internal;
  using P = Packet<Scalar>;
  constexpr int L = kPacketSize<Scalar>;
  P acc[NV][CB];
  for (int v = 0; v < NV; ++v) {
    for (int c = 0; c < CB; ++c) acc[v][c] = ei::pset1<P>(Scalar(0));
  }
  for (int p = 0; p < n; ++p) {
    const Scalar* ap = a + static_cast<Eigen::Index>(p) * lda + v0 * L;
    const Scalar* bp = b + static_cast<Eigen::Index>(p) * ldb + c0;
    P av[NV];
    for (int v = 0; v < NV; ++v) av[v] = ei::ploadu<P>(ap + v * L);
    for (int c = 0; c < CB; ++c) {
      const P bc = ei::pset1<P>(bp[c]);
      for (int v = 0; v < NV; ++v) acc[v][c] = ei::pmadd(av[v], bc, acc[v][c]);
    }
  }
  for (int c = 0; c < CB; ++c) {
    for (int v = 0; v < NV; ++v) {
      ei::pstoreu(out + static_cast<Eigen::Index>(c0 + c) * ldo + (v0 + v) * L,
                  acc[v][c]);
    }
  }
}

template <typename Scalar, int NV>
inline void ReduceRows(const Scalar* a, int lda, const Scalar* b, int ldb,
                       int n, int v0, int cols, Scalar* out, int ldo) {
  int c = 0;
  for (; c + 8 <= cols; c += 8) {
    ReduceBlock<Scalar, NV, 8>(a, lda, b, ldb, n, v0, c, out, ldo);
  }
  if (cols - c >= 4) {
    ReduceBlock<Scalar, NV, 4>(a, lda, b, ldb, n, v0, c, out, ldo);
    c += 4;
  }
  if (cols - c >= 2) {
    ReduceBlock<Scalar, NV, 2>(a, lda, b, ldb, n, v0, c, out, ldo);
    c += 2;
  }
  if (cols - c >= 1) {
    ReduceBlock<Scalar, NV, 1>(a, lda, b, ldb, n, v0, c, out, ldo);
  }
}

// out = A B^T: A is (packets * L) x n, B is cols x n (column strides lda,
// ldb), out is (packets * L) x cols with leading dimension ldo.
template <typename Scalar>
void Reduce(const Scalar* a, int lda, const Scalar* b, int ldb, int n,
            int packets, int cols, Scalar* out, int ldo) {
  int v = 0;
  for (; v + 3 <= packets; v += 3) {
    ReduceRows<Scalar, 3>(a, lda, b, ldb, n, v, cols, out, ldo);
  }
  if (packets - v == 2) {
    ReduceRows<Scalar, 2>(a, lda, b, ldb, n, v, cols, out, ldo);
  } else if (packets - v == 1) {
    ReduceRows<Scalar, 1>(a, lda, b, ldb, n, v, cols, out, ldo);
  }
}

// tanh of one packet: Eigen's for float, FastTanhOp for double.
template <typename Scalar>
inline Packet<Scalar> PacketTanh(const Packet<Scalar>& x) {
  if constexpr (std::is_same_v<Scalar, double>) {
    return FastTanhOp().packetOp(x);
  } else {
    return Eigen::internal::ptanh(x);
  }
}

}  // namespace mlp_internal

template <typename Scalar>
class Mlp {
 public:
  using Matrix = MatrixX<Scalar>;
  using Vector = VectorX<Scalar>;
  using MatrixMap = Eigen::Map<Matrix>;
  using ConstMatrixMap = Eigen::Map<const Matrix>;
  using VectorMap = Eigen::Map<Vector>;
  using ConstVectorMap = Eigen::Map<const Vector>;

  // Scratch space for passes over at most max_patterns patterns. One per
  // chunk (or per thread); never shared by concurrent passes.
  struct Workspace {
    Workspace() = default;
    Workspace(const Mlp& mlp, int max_patterns)
        : hidden(mlp.hidden_units() + 1, max_patterns),
          output(mlp.num_outputs(), max_patterns),
          hidden_delta(mlp.hidden_units(), max_patterns),
          gradient(mlp.num_parameters()) {}
    int max_patterns() const { return static_cast<int>(hidden.cols()); }

    Matrix hidden;        // tanh activations H, then a row of ones
    Matrix output;        // outputs Y, then the errors Y - D after Gradient()
    Matrix hidden_delta;  // back-propagated Delta
    Vector gradient;      // dE/dw summed over the pass, NetworkWeights layout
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
  // errors Y - D in ws->output's first n columns.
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
  // values) instead of ws->gradient.
  double Gradient(const Eigen::Ref<const Matrix>& inputs,
                  const Eigen::Ref<const Matrix>& targets, Workspace* ws,
                  Scalar* gradient) const {
    const int n = static_cast<int>(inputs.cols());
    const double e = Error(inputs, targets, ws);
    const auto err = ws->output.leftCols(n);
    const auto h_aug = ws->hidden.leftCols(n);
    const auto h = h_aug.topRows(hidden_units_);
    auto delta = ws->hidden_delta.leftCols(n);
    Scalar* g = gradient;
    // [dW2 db2] = Err [H; 1]^T in one product.
    MatrixMap g_w2b2(g + w2_offset(), num_outputs_, hidden_units_ + 1);
    g_w2b2.noalias() = err * h_aug.transpose();
    delta.noalias() = w2().transpose() * err;
    delta.array() *= (Scalar(1) - h.array().square());
    if (inputs.rows() == num_inputs_ + 1) {
      MatrixMap g_w1b1(g, hidden_units_, num_inputs_ + 1);
      g_w1b1.noalias() = delta * inputs.transpose();
    } else {
      MatrixMap g_w1(g, hidden_units_, num_inputs_);
      VectorMap g_b1(g + b1_offset(), hidden_units_);
      g_w1.noalias() = delta * inputs.transpose();
      g_b1.noalias() = delta.rowwise().sum();
    }
    return e;
  }

 private:
  // Constant after construction.
  int num_inputs_;
  int hidden_units_;
  int num_outputs_;

  Vector params_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_MLP_H_

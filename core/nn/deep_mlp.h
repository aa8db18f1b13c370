// Networks with more than one tanh hidden layer, in float or double.
//
// Shape: num_inputs -> hidden_layers x hidden_units (tanh) -> num_outputs
// (linear). All parameters live in one vector with the NetworkWeights layout
// (core/nn/network.h): layer by layer, [W_l b_l] as one column-major
// rows x (cols + 1) matrix. Patterns are columns; every activation matrix
// carries a last row of ones, so each layer is ONE matrix product:
//   H_1 = tanh([W_1 b_1] [X; 1]),  H_l = tanh([W_l b_l] [H_{l-1}; 1]),
//   Y = [W_out b_out] [H_L; 1],  Err = Y - D,
//   [dW_out db_out] = Err [H_L; 1]^T,  Delta_L = (W_out^T Err) .* (1 - H_L.^2),
//   [dW_l db_l] = Delta_l [H_{l-1}; 1]^T,
//   Delta_{l-1} = (W_l^T Delta_l) .* (1 - H_{l-1}.^2),
// with E = 1/2 sum Err^2 summed over the patterns (eq. 3.1). Each product
// runs over a whole chunk of patterns as one call of Eigen's blocked GEMM
// kernel (deep_mlp_internal::Gemm) into a Workspace allocated before
// training; nothing loops over patterns. The one-hidden-
// layer networks of the trainer use Mlp (core/nn/mlp.h) instead, whose kernels
// are tuned for that shape; DeepMlp accepts hidden_layers = 1 too (tests
// compare the two). Both serve BatchGradient (core/nn/batch_gradient.h)
// through the same interface.
//
// Thread-safety: a DeepMlp is thread-compatible; its const methods may run
// concurrently as long as each thread passes its own Workspace.
#ifndef ROBOEMU_CORE_NN_DEEP_MLP_H_
#define ROBOEMU_CORE_NN_DEEP_MLP_H_

#include <algorithm>
#include <cassert>
#include <memory>
#include <vector>

#include "core/base/eigen.h"
#include "core/base/random.h"
#include "core/nn/fast_tanh.h"
#include "core/nn/mlp.h"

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

namespace deep_mlp_internal {

// dst = op(A) op(B), column-major, through the blocked GEMM kernel behind
// Eigen's operator* (Eigen 3.4's general_matrix_matrix_product), with its
// packing buffers allocated once at construction. Eigen's own products
// keep those buffers on the stack only up to EIGEN_STACK_ALLOCATION_LIMIT
// (128 KB) and go to the heap above it, which 128-unit layers reach; the
// training loop must not allocate. op(X) is X, or X^T when kTransX.
template <typename Scalar, bool kTransA, bool kTransB>
class Gemm {
 public:
  Gemm() = default;
  // Buffers for products of at most max_rows x max_cols with inner
  // dimension at most max_depth.
  Gemm(Eigen::Index max_rows, Eigen::Index max_cols, Eigen::Index max_depth)
      : blocking_(std::make_unique<Blocking>(max_rows, max_cols, max_depth,
                                             /*num_threads=*/1,
                                             /*l3_blocking=*/true)) {
    blocking_->allocateAll();
  }

  // dst (rows x cols, leading dimension ld_dst) = op(A) op(B), with op(A)
  // rows x depth and op(B) depth x cols; lda and ldb are the leading
  // dimensions of A and B as stored (column-major).
  void Assign(Eigen::Index rows, Eigen::Index cols, Eigen::Index depth,
              const Scalar* a, Eigen::Index lda, const Scalar* b,
              Eigen::Index ldb, Scalar* dst, Eigen::Index ld_dst) {
    Eigen::Map<MatrixX<Scalar>, 0, Eigen::OuterStride<>>(
        dst, rows, cols, Eigen::OuterStride<>(ld_dst))
        .setZero();  // the kernel accumulates: dst += op(A) op(B)
    Product::run(rows, cols, depth, a, lda, b, ldb, dst, 1, ld_dst, Scalar(1),
                 *blocking_, nullptr);
  }

 private:
  using Blocking =
      Eigen::internal::gemm_blocking_space<Eigen::ColMajor, Scalar, Scalar,
                                           Eigen::Dynamic, Eigen::Dynamic,
                                           Eigen::Dynamic, 1, false>;
  // A transposed column-major matrix is the same memory read row-major.
  using Product = Eigen::internal::general_matrix_matrix_product<
      Eigen::Index, Scalar, kTransA ? Eigen::RowMajor : Eigen::ColMajor, false,
      Scalar, kTransB ? Eigen::RowMajor : Eigen::ColMajor, false,
      Eigen::ColMajor, 1>;
  std::unique_ptr<Blocking> blocking_;  // owns the packing buffers
};

}  // namespace deep_mlp_internal

template <typename ScalarType>
class DeepMlp {
 public:
  using Scalar = ScalarType;
  using Matrix = MatrixX<Scalar>;
  using Vector = VectorX<Scalar>;
  using MatrixMap = Eigen::Map<Matrix>;
  using ConstMatrixMap = Eigen::Map<const Matrix>;

  // Scratch space for passes over at most max_patterns patterns. One per
  // ParallelFor slot; never shared by concurrent passes. Move-only.
  struct Workspace {
    Workspace() = default;
    Workspace(const DeepMlp& net, int max_patterns)
        : hidden(net.hidden_layers(),
                 Matrix(net.hidden_units() + 1, max_patterns)),
          output(net.num_outputs(), max_patterns),
          delta(net.hidden_units(), max_patterns),
          delta_next(net.hidden_units(), max_patterns) {
      for (int l = 0; l <= net.hidden_layers(); ++l) {
        const int rows = net.LayerRows(l);
        const int cols = net.LayerCols(l) + 1;
        forward.emplace_back(rows, max_patterns, cols);
        layer_gradient.emplace_back(rows, cols, max_patterns);
        backward.emplace_back(net.hidden_units(), max_patterns, rows);
      }
    }
    int max_patterns() const { return static_cast<int>(output.cols()); }

    std::vector<Matrix> hidden;  // per hidden layer: H_l, then a row of ones
    Matrix output;               // Y, then the errors Y - D
    Matrix delta;                // back-propagated Delta of one layer
    Matrix delta_next;           // and of the layer below it
    // Per layer l: [W_l b_l] [H_{l-1}; 1]; Delta_l [H_{l-1}; 1]^T;
    // W_l^T Delta_l.
    std::vector<deep_mlp_internal::Gemm<Scalar, false, false>> forward;
    std::vector<deep_mlp_internal::Gemm<Scalar, false, true>> layer_gradient;
    std::vector<deep_mlp_internal::Gemm<Scalar, true, false>> backward;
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
    for (int l = 0; l <= hidden_layers_; ++l) {
      offsets_.push_back(offset);
      offset += LayerRows(l) * (LayerCols(l) + 1);
    }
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

  const Vector& parameters() const { return params_; }
  // Copies (and rounds, for float) double parameters in; no allocation.
  void SetParameters(const Eigen::Ref<const VectorXd>& params) {
    assert(params.size() == params_.size());
    params_ = params.template cast<Scalar>();
  }

  // Forward pass over augmented inputs ((num_inputs + 1) x n, last row
  // ones; n <= ws->max_patterns()): fills the first n columns of
  // ws->hidden and ws->output.
  void Forward(const Eigen::Ref<const Matrix>& inputs, Workspace* ws) const {
    const int n = static_cast<int>(inputs.cols());
    assert(n <= ws->max_patterns());
    assert(inputs.rows() == num_inputs_ + 1);
    const int h = hidden_units_;
    const Scalar* in = inputs.data();
    Eigen::Index ld_in = n == 1 ? inputs.rows() : inputs.outerStride();
    for (int l = 0; l <= hidden_layers_; ++l) {
      const bool top = l == hidden_layers_;
      Scalar* out = top ? ws->output.data() : ws->hidden[l].data();
      const Eigen::Index ld_out = top ? num_outputs_ : h + 1;
      ws->forward[l].Assign(LayerRows(l), n, LayerCols(l) + 1, LayerData(l),
                            LayerRows(l), in, ld_in, out, ld_out);
      if (top) break;
      // tanh over the whole contiguous block (one SIMD run), then the ones
      // row again.
      auto activations = ws->hidden[l].leftCols(n);
      TanhInPlaceContiguous<Scalar>(activations);
      activations.row(h).setOnes();
      in = out;
      ld_in = ld_out;
    }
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

  // BatchGradient's chunk interface (see Mlp): the kernels read the
  // parameters in place, so there is nothing to pack and a packed gradient
  // is the gradient itself.
  struct PackedWeights {
    PackedWeights() = default;
    explicit PackedWeights(const DeepMlp&) {}
  };
  void PackWeights(PackedWeights*) const {}
  int packed_gradient_size() const { return num_parameters(); }
  double GradientPacked(const Eigen::Ref<const Matrix>& inputs,
                        const Eigen::Ref<const Matrix>& targets,
                        const PackedWeights&, Workspace* ws,
                        Scalar* packed_gradient) const {
    return Gradient(inputs, targets, ws, packed_gradient);
  }
  template <typename T>
  void UnpackGradient(const T* packed, T* gradient) const {
    std::copy_n(packed, num_parameters(), gradient);
  }

  // Returns E summed over the n patterns and writes dE/dw summed over them
  // to `gradient` (num_parameters() values). `inputs` must be augmented
  // ((num_inputs + 1) x n, last row ones): the bias gradients then come out
  // of the weight products.
  double Gradient(const Eigen::Ref<const Matrix>& inputs,
                  const Eigen::Ref<const Matrix>& targets, Workspace* ws,
                  Scalar* gradient) const {
    assert(inputs.rows() == num_inputs_ + 1);
    const int n = static_cast<int>(inputs.cols());
    const int top = hidden_layers_;
    const double e = Error(inputs, targets, ws);
    const int h = hidden_units_;
    // Err (outputs x n), then each layer's Delta (h x n), back to front.
    const Scalar* upper = ws->output.data();
    Eigen::Index ld_upper = num_outputs_;
    for (int l = top; l >= 0; --l) {
      const Scalar* below = l == 0 ? inputs.data() : ws->hidden[l - 1].data();
      const Eigen::Index ld_below =
          l == 0 ? (n == 1 ? inputs.rows() : inputs.outerStride()) : h + 1;
      ws->layer_gradient[l].Assign(LayerRows(l), LayerCols(l) + 1, n, upper,
                                   ld_upper, below, ld_below,
                                   gradient + offsets_[l], LayerRows(l));
      if (l == 0) break;
      ws->backward[l].Assign(h, n, LayerRows(l), LayerData(l), LayerRows(l),
                             upper, ld_upper, ws->delta_next.data(), h);
      ScaleByTanhSlope(ws->hidden[l - 1].leftCols(n),
                       ws->delta_next.leftCols(n));
      ws->delta.swap(ws->delta_next);  // swaps buffers, copies nothing
      upper = ws->delta.data();
      ld_upper = h;
    }
    return e;
  }

 private:
  // [W_l b_l], column-major with leading dimension LayerRows(l); W_l is
  // its first LayerCols(l) columns.
  const Scalar* LayerData(int l) const { return params_.data() + offsets_[l]; }

  // delta .*= 1 - H^2 over H's unit rows (not its ones row).
  template <typename HiddenBlock, typename DeltaBlock>
  void ScaleByTanhSlope(const HiddenBlock& hidden, DeltaBlock delta) const {
    const auto units = hidden.topRows(hidden_units_).array();
    delta.array() *= Scalar(1) - units.square();
  }

  // Constant after construction.
  int num_inputs_;
  int hidden_units_;
  int hidden_layers_;
  int num_outputs_;
  std::vector<int> offsets_;  // of [W_l b_l], l in [0, hidden_layers]

  Vector params_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_NN_DEEP_MLP_H_

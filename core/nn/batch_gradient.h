// The chunked batch gradient (docs/model.md §8) of a one- or multi-layer
// network: deterministic whatever the thread count.
//
// The P patterns are split into fixed-size chunks (chunk_size patterns,
// never "one per thread"). Each chunk has its own gradient buffer,
// accumulated in Scalar over the chunk's patterns. The chunk sums are added
// in double along a tree of fixed shape: consecutive groups of
// kChunksPerGroup chunks are summed in chunk order (by whichever thread
// finishes a group's last chunk, while other chunks still run), then the
// group sums in group order. The order of every addition depends only on
// the chunks, so the result is bit-identical with 1, 2 or 8 threads, and
// the serial tail of a cycle is the short sum over groups. The parameters
// are packed for the kernels once per Compute(), and chunk gradients stay
// in the kernels' packed layout until the end. The activation scratch (a
// Workspace) belongs to a ParallelFor slot, not a chunk, so it stays in
// cache from one chunk to the next. Everything is allocated at
// construction: Compute(), Error() and Outputs() allocate nothing through
// Eigen (ErrorWithReadout() sizes per-slot scratch of its own as it goes).
//
// Network is Mlp<Scalar> (core/nn/mlp.h) or DeepMlp<Scalar>
// (core/nn/deep_mlp.h). Both provide, for patterns as columns with
// augmented inputs ((num_inputs + 1) x n, last row ones):
//   Scalar, num_parameters(), num_outputs();
//   Workspace(const Network&, int max_patterns), ws.output;
//   Forward(inputs, ws) and Error(inputs, targets, ws) -> E;
//   PackedWeights(const Network&), PackWeights(PackedWeights*);
//   packed_gradient_size(), GradientPacked(inputs, targets, packed weights,
//   ws, Scalar* packed gradient) -> E, UnpackGradient(packed, gradient).
//
// Thread-safety: one BatchGradient serves one training job; its methods must
// not run concurrently with each other (they use the chunk workspaces), but
// they spread their chunks over the shared pool.
#ifndef ROBOEMU_CORE_NN_BATCH_GRADIENT_H_
#define ROBOEMU_CORE_NN_BATCH_GRADIENT_H_

#include <algorithm>
#include <atomic>
#include <cassert>
#include <memory>
#include <vector>

#include "core/base/eigen.h"
#include "core/base/parallel_for.h"
#include "core/base/thread_pool.h"
#include "core/nn/pattern_source.h"

namespace roboemu {

template <typename Network>
class BatchGradient {
 public:
  using Scalar = typename Network::Scalar;
  using Matrix = MatrixX<Scalar>;

  // Chunks per group of the summation tree (see the file comment).
  static constexpr int kChunksPerGroup = 8;

  // Converts `patterns` to Scalar once, inputs augmented with a row of
  // ones (the biases fold into the products), and allocates, for networks
  // shaped like `net`, one gradient buffer per chunk
  // and one workspace per ParallelFor slot of `pool` (not owned, may be
  // null; every call must pass the same pool), of which at most
  // max_threads (> 0; 0 = all) work on it at once. chunk_size >= 1.
  BatchGradient(const Network& net, const PatternSet& patterns, int chunk_size,
                ThreadPool* pool, int max_threads = 0)
      : chunk_size_(std::max(1, chunk_size)),
        pool_(pool),
        max_threads_(max_threads),
        inputs_(Augment(patterns.inputs)),
        targets_(patterns.targets.template cast<Scalar>()),
        packed_weights_(net) {
    const int p = size();
    const int chunks = NumChunks(0, p);
    const int groups = NumGroups(chunks);
    const int rows = std::min(chunk_size_, std::max(1, p));
    for (int s = 0; s < ParallelForSlots(pool, max_threads); ++s) {
      workspaces_.emplace_back(net, rows);
    }
    chunk_gradients_.resize(net.packed_gradient_size(), chunks);
    chunk_errors_.assign(chunks, 0.0);
    group_gradients_.resize(net.packed_gradient_size(), groups);
    group_errors_.assign(groups, 0.0);
    group_pending_ = std::make_unique<std::atomic<int>[]>(groups);
    total_gradient_.resize(net.packed_gradient_size());
    readout_errors_.assign(chunks, 0.0);
    readout_scratch_.resize(workspaces_.size());
  }

  int size() const { return static_cast<int>(inputs_.cols()); }
  int chunk_size() const { return chunk_size_; }
  // Inputs with a last row of ones: (num_inputs + 1) x P.
  const Matrix& inputs() const { return inputs_; }
  const Matrix& targets() const { return targets_; }

  // Returns the number of chunks covering [begin, end).
  int NumChunks(int begin, int end) const {
    return (end - begin + chunk_size_ - 1) / chunk_size_;
  }

  // Returns E (eq. 3.1) summed over patterns [begin, end) and replaces
  // *gradient (already sized num_parameters) with dE/dw summed over them.
  // Chunks start at `begin`.
  double Compute(const Network& net, int begin, int end, VectorXd* gradient) {
    assert(gradient->size() == net.num_parameters());
    const int chunks = NumChunks(begin, end);
    const int groups = NumGroups(chunks);
    for (int g = 0; g < groups; ++g) {
      group_pending_[g].store(ChunksInGroup(g, chunks),
                              std::memory_order_relaxed);
    }
    net.PackWeights(&packed_weights_);
    ParallelForWithSlots(
        pool_, chunks,
        [&](int c, int slot) {
          const int first = begin + c * chunk_size_;
          const int n = std::min(chunk_size_, end - first);
          chunk_errors_[c] = net.GradientPacked(
              inputs_.middleCols(first, n), targets_.middleCols(first, n),
              packed_weights_, &workspaces_[slot],
              chunk_gradients_.col(c).data());
          // The thread finishing a group's last chunk sums the group; the
          // acquire-release count makes the other chunks' writes visible.
          const int g = c / kChunksPerGroup;
          if (group_pending_[g].fetch_sub(1, std::memory_order_acq_rel) == 1) {
            SumGroup(g, chunks);
          }
        },
        max_threads_);
    double e = 0.0;
    total_gradient_.setZero();
    for (int g = 0; g < groups; ++g) {
      e += group_errors_[g];
      total_gradient_ += group_gradients_.col(g);
    }
    net.UnpackGradient(total_gradient_.data(), gradient->data());
    return e;
  }

  // Returns E summed over all patterns, forward only.
  double Error(const Network& net) {
    const int chunks = ForEachChunk([&](int c, int slot, int first, int n) {
      chunk_errors_[c] =
          net.Error(inputs_.middleCols(first, n), targets_.middleCols(first, n),
                    &workspaces_[slot]);
    });
    double e = 0.0;
    for (int c = 0; c < chunks; ++c) e += chunk_errors_[c];
    return e;
  }

  // For a source with a readout, in one forward pass: returns E summed over
  // all patterns and sets *measured_error to half the sum of the squared
  // differences between the readout of the outputs and `measured`
  // (num_measured x P), so that both are in E's units. Summed in chunk
  // order, deterministic whatever the thread count.
  double ErrorWithReadout(const Network& net, const OutputReadout& readout,
                          const MatrixXd& measured, double* measured_error) {
    assert(measured.cols() == size());
    const int chunks = ForEachChunk([&](int c, int slot, int first, int n) {
      net.Forward(inputs_.middleCols(first, n), &workspaces_[slot]);
      ReadoutScratch& scratch = readout_scratch_[slot];
      scratch.outputs =
          workspaces_[slot].output.leftCols(n).template cast<double>();
      chunk_errors_[c] =
          0.5 * (scratch.outputs -
                 targets_.middleCols(first, n).template cast<double>())
                    .squaredNorm();
      readout.Read(scratch.outputs, &scratch.measured);
      readout_errors_[c] =
          0.5 *
          (scratch.measured - measured.middleCols(first, n)).squaredNorm();
    });
    double e = 0.0, m = 0.0;
    for (int c = 0; c < chunks; ++c) {
      e += chunk_errors_[c];
      m += readout_errors_[c];
    }
    *measured_error = m;
    return e;
  }

  // Replaces *outputs with the network's outputs on every pattern
  // (num_outputs x P, double).
  void Outputs(const Network& net, MatrixXd* outputs) {
    outputs->resize(net.num_outputs(), size());
    ForEachChunk([&](int, int slot, int first, int n) {
      net.Forward(inputs_.middleCols(first, n), &workspaces_[slot]);
      outputs->middleCols(first, n) =
          workspaces_[slot].output.leftCols(n).template cast<double>();
    });
  }

 private:
  // Runs visit(chunk, slot, first, n) over the pool for every chunk of all
  // the patterns (columns [first, first + n)); returns the chunk count.
  template <typename Visit>
  int ForEachChunk(Visit visit) {
    const int p = size();
    const int chunks = NumChunks(0, p);
    ParallelForWithSlots(
        pool_, chunks,
        [&](int c, int slot) {
          const int first = c * chunk_size_;
          visit(c, slot, first, std::min(chunk_size_, p - first));
        },
        max_threads_);
    return chunks;
  }

  static int NumGroups(int chunks) {
    return (chunks + kChunksPerGroup - 1) / kChunksPerGroup;
  }
  static int ChunksInGroup(int group, int chunks) {
    return std::min(kChunksPerGroup, chunks - group * kChunksPerGroup);
  }

  // Sums group g's chunk gradients and errors in chunk order, in double.
  void SumGroup(int g, int chunks) {
    const int first = g * kChunksPerGroup;
    const int last = first + ChunksInGroup(g, chunks);
    auto sum = group_gradients_.col(g);
    sum = chunk_gradients_.col(first).template cast<double>();
    double e = chunk_errors_[first];
    for (int c = first + 1; c < last; ++c) {
      sum += chunk_gradients_.col(c).template cast<double>();
      e += chunk_errors_[c];
    }
    group_errors_[g] = e;
  }

  static Matrix Augment(const MatrixXd& inputs) {
    Matrix out(inputs.rows() + 1, inputs.cols());
    out.topRows(inputs.rows()) = inputs.template cast<Scalar>();
    out.row(inputs.rows()).setOnes();
    return out;
  }

  // Constant after construction.
  const int chunk_size_;
  ThreadPool* const pool_;  // Not owned; may be null.
  const int max_threads_;
  const Matrix inputs_;
  const Matrix targets_;

  // Written by Compute() before its chunks start, then only read.
  typename Network::PackedWeights packed_weights_;
  std::vector<typename Network::Workspace> workspaces_;  // per slot
  // Packed (packed_gradient_size()) x chunks; each column written by
  // the chunk's thread, read by the thread summing its group.
  Matrix chunk_gradients_;
  std::vector<double> chunk_errors_;
  MatrixXd group_gradients_;  // packed x groups, SumGroup()'s results
  std::vector<double> group_errors_;
  // Per group, the chunks not yet finished in this Compute().
  std::unique_ptr<std::atomic<int>[]> group_pending_;
  VectorXd total_gradient_;  // packed, the sum over groups
  // ErrorWithReadout()'s per-chunk measured errors and per-slot scratch.
  struct ReadoutScratch {
    MatrixXd outputs;
    MatrixXd measured;
  };
  std::vector<double> readout_errors_;
  std::vector<ReadoutScratch> readout_scratch_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_NN_BATCH_GRADIENT_H_

// Benchmarks of one batch training cycle (docs/model.md §8), the forward pass
// alone and the single-core GEMM peak. bench/README.md says what is measured
// and how the flops are counted; bench/run_training_bench.sh compares the
// results with the PyTorch and FANN peers.
//
// Names (the runner parses them):
//   TrainCycle/<float|double>/<I-H-O>/N:<patterns>/threads:<T>
//   DeepCycle/<float|double>/<I-H-...-H-O>/N:<rows>/mb:<minibatches>/threads:<T>
//   Forward/<Mlp|EvaluateNetwork>/<float|double>/<I-H-O>/N:<patterns>
//   GemmPeak/<float|double>/<size>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "benchmark/benchmark.h"
#include "core/base/eigen.h"
#include "core/base/process_tuning.h"
#include "core/base/random.h"
#include "core/base/thread_pool.h"
#include "core/nn/batch_gradient.h"
#include "core/nn/deep_mlp.h"
#include "core/nn/mlp.h"
#include "core/nn/network.h"
#include "core/nn/pattern_source.h"
#include "core/training/optimizer.h"
#include "core/training/trainer.h"

namespace roboemu {
namespace {

struct Shape {
  int inputs;
  int hidden;
  int outputs;
};

constexpr Shape kShapes[] = {{3, 40, 34}, {6, 40, 34}, {3, 20, 3}};
constexpr int kPatternCounts[] = {400, 4000, 40000};
constexpr int kThreadCounts[] = {1, 2};
constexpr int kPeakGemmSize = 2048;

// The best recipes' per-sensor networks (core/emulator/presets.cc): rows
// are vehicle patterns x 34 sensors, Adam over `minibatches` per cycle.
struct DeepShape {
  const char* recipe;
  int inputs;
  int hidden;
  int layers;
  int outputs;
  int rows;
  int minibatches;
};

constexpr DeepShape kDeepShapes[] = {
    {"best_en1", 5, 64, 2, 1, 24000 * 34, 96},
    {"best_en3", 17, 96, 2, 2, 16000 * 34, 32},
};

std::string DeepShapeName(const DeepShape& s) {
  std::string name = absl::StrCat(s.inputs);
  for (int l = 0; l < s.layers; ++l) absl::StrAppend(&name, "-", s.hidden);
  absl::StrAppend(&name, "-", s.outputs);
  return name;
}

std::string ShapeName(const Shape& s) {
  return absl::StrCat(s.inputs, "-", s.hidden, "-", s.outputs);
}

template <typename Scalar>
const char* PrecisionName() {
  return sizeof(Scalar) == sizeof(float) ? "float" : "double";
}

// Nominal flops of one cycle, per bench/README.md: per pattern
// 4IH + 6HO + 5H + 3O (multiply-add = 2, tanh = 0), plus 2 per parameter
// for the update.
double CycleFlops(const Shape& s, int n) {
  const double i = s.inputs, h = s.hidden, o = s.outputs;
  const double per_pattern = 4 * i * h + 6 * h * o + 5 * h + 3 * o;
  return n * per_pattern +
         2.0 * MlpNumParameters(s.inputs, s.hidden, s.outputs);
}

// Nominal flops of one deep cycle (bench/README.md): per row, the forward
// pass (2 in out + out per layer), the error (O), every layer's gradient
// (2 in out + out), the back-propagation below the output layer (2 in out
// per layer above the first) and tanh' (3 per hidden unit); then the
// forward pass again for the cycle's E, and 2 flops per parameter for each
// minibatch's update.
double DeepCycleFlops(const DeepShape& s) {
  double forward = 0.0;
  double backprop = 0.0;
  for (int l = 0; l <= s.layers; ++l) {
    const double in = l == 0 ? s.inputs : s.hidden;
    const double out = l == s.layers ? s.outputs : s.hidden;
    forward += 2 * in * out + out;
    if (l > 0) backprop += 2 * in * out;
  }
  const double per_row = forward + s.outputs + forward + backprop +
                         3.0 * s.hidden * s.layers + forward + s.outputs;
  const double params = static_cast<double>(
      DeepNumParameters(s.inputs, s.hidden, s.layers, s.outputs));
  return s.rows * per_row + 2.0 * params * s.minibatches;
}

// Forward alone: 2IH + H + 2HO + O per pattern.
double ForwardFlops(const Shape& s, int n) {
  const double i = s.inputs, h = s.hidden, o = s.outputs;
  return n * (2 * i * h + h + 2 * h * o + o);
}

// Random scaled patterns in [-1, 1] (docs/model.md §6); the values do not
// change the speed of the cycle.
PatternSet RandomPatterns(const Shape& s, int n, Rng& rng) {
  PatternSet set;
  set.inputs.resize(s.inputs, n);
  set.targets.resize(s.outputs, n);
  for (int64_t k = 0; k < set.inputs.size(); ++k) {
    set.inputs.data()[k] = Uniform(rng, -1.0, 1.0);
  }
  for (int64_t k = 0; k < set.targets.size(); ++k) {
    set.targets.data()[k] = Uniform(rng, -1.0, 1.0);
  }
  return set;
}

void SetCounters(benchmark::State& state, int n, double flops) {
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(n));
  state.counters["GFLOPS"] = benchmark::Counter(
      flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

// One batch training cycle as the trainer's kBatch algorithm runs it:
// BatchGradient::Compute (forward, backward and the per-chunk gradients of
// every chunk, spread over the pool, summed in chunk order) and one
// gradient-descent step on the mean gradient.
template <typename Scalar>
void BM_TrainCycle(benchmark::State& state, Shape shape, int n, int threads) {
  Rng rng(1);
  const PatternSet patterns = RandomPatterns(shape, n, rng);
  Mlp<Scalar> mlp(shape.inputs, shape.hidden, shape.outputs);
  mlp.SetParameters(InitialMlpWeights(shape.inputs, shape.hidden, shape.outputs,
                                      1.0, 0.1, rng));
  // With one thread no pool: ParallelFor runs inline. Otherwise a pool of
  // `threads`, the caller being one of them, as the trainer uses it.
  std::unique_ptr<ThreadPool> pool;
  if (threads > 1) pool = std::make_unique<ThreadPool>(threads);
  BatchGradient<Mlp<Scalar>> batch(mlp, patterns, TrainingOptions().chunk_size,
                                   pool.get());
  VectorXd gradient(mlp.num_parameters());
  const Scalar step = static_cast<Scalar>(0.01 / n);  // rate on the mean

  // One untimed cycle: faults the workspaces in and wakes the pool.
  batch.Compute(mlp, 0, n, &gradient);
  for (auto _ : state) {
    const double e = batch.Compute(mlp, 0, n, &gradient);
    benchmark::DoNotOptimize(e);
    mlp.parameters() -= step * gradient.cast<Scalar>();
    benchmark::ClobberMemory();
  }
  SetCounters(state, n, CycleFlops(shape, n));
}

// One Adam cycle of the trainer on a deep network (Run::AdamCycle in
// core/training/trainer.cc): per minibatch, the chunked gradient
// (BatchGradient::Compute over the pool) and one Adam update of the double
// weights; then E over the whole set, forward only.
template <typename Scalar>
void BM_DeepCycle(benchmark::State& state, DeepShape shape, int threads) {
  Rng rng(4);
  const PatternSet patterns = RandomPatterns(
      Shape{shape.inputs, shape.hidden, shape.outputs}, shape.rows, rng);
  DeepMlp<Scalar> net(shape.inputs, shape.hidden, shape.layers, shape.outputs);
  VectorXd weights = InitialNetworkWeights(
      shape.inputs, shape.hidden, shape.layers, shape.outputs, 2.0, 0.05, rng);
  std::unique_ptr<ThreadPool> pool;
  if (threads > 1) pool = std::make_unique<ThreadPool>(threads);
  TrainingOptions options;
  options.algorithm = Algorithm::kAdam;
  options.adam_minibatches = shape.minibatches;
  BatchGradient<DeepMlp<Scalar>> batch(net, patterns, options.chunk_size,
                                       pool.get());
  AdamState adam;
  adam.m = VectorXd::Zero(weights.size());
  adam.v = VectorXd::Zero(weights.size());
  VectorXd gradient(weights.size());
  auto cycle = [&] {
    const int p = shape.rows;
    const int m = shape.minibatches;
    for (int b = 0; b < m; ++b) {
      const int begin = static_cast<int>(int64_t{p} * b / m);
      const int end = static_cast<int>(int64_t{p} * (b + 1) / m);
      net.SetParameters(weights);
      batch.Compute(net, begin, end, &gradient);
      gradient /= static_cast<double>(end - begin);
      AdamUpdate(options, 1e-4, gradient, &adam, weights);
    }
    net.SetParameters(weights);
    return batch.Error(net);
  };
  cycle();  // untimed: faults the workspaces in and wakes the pool
  for (auto _ : state) {
    const double e = cycle();
    benchmark::DoNotOptimize(e);
    benchmark::ClobberMemory();
  }
  SetCounters(state, shape.rows, DeepCycleFlops(shape));
}

// Forward pass of Mlp<Scalar> over all n patterns into one workspace.
template <typename Scalar>
void BM_ForwardMlp(benchmark::State& state, Shape shape, int n) {
  Rng rng(2);
  const PatternSet patterns = RandomPatterns(shape, n, rng);
  const MatrixX<Scalar> inputs = patterns.inputs.cast<Scalar>();
  Mlp<Scalar> mlp(shape.inputs, shape.hidden, shape.outputs);
  mlp.SetParameters(InitialMlpWeights(shape.inputs, shape.hidden, shape.outputs,
                                      1.0, 0.1, rng));
  typename Mlp<Scalar>::Workspace ws(mlp, n);
  mlp.Forward(inputs, &ws);  // untimed: faults the workspace in
  for (auto _ : state) {
    mlp.Forward(inputs, &ws);
    benchmark::DoNotOptimize(ws.output.data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, n, ForwardFlops(shape, n));
}

// The query path: EvaluateNetwork (core/nn/network.h) on a published network.
void BM_ForwardEvaluateNetwork(benchmark::State& state, Shape shape, int n) {
  Rng rng(3);
  const PatternSet patterns = RandomPatterns(shape, n, rng);
  NetworkWeights network;
  network.num_inputs = shape.inputs;
  network.hidden_units = shape.hidden;
  network.num_outputs = shape.outputs;
  network.weights = InitialMlpWeights(shape.inputs, shape.hidden, shape.outputs,
                                      1.0, 0.1, rng);
  MatrixXd outputs(shape.outputs, n);
  EvaluateNetwork(network, patterns.inputs, &outputs);  // untimed warm-up
  for (auto _ : state) {
    EvaluateNetwork(network, patterns.inputs, &outputs);
    benchmark::DoNotOptimize(outputs.data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, n, ForwardFlops(shape, n));
}

// Single-core arithmetic peak: one size x size x size Eigen product on one
// thread (2 size^3 flops).
template <typename Scalar>
void BM_GemmPeak(benchmark::State& state, int size) {
  Eigen::setNbThreads(1);
  const MatrixX<Scalar> a = MatrixX<Scalar>::Random(size, size);
  const MatrixX<Scalar> b = MatrixX<Scalar>::Random(size, size);
  MatrixX<Scalar> c(size, size);
  c.noalias() = a * b;  // untimed: faults c and Eigen's blocking buffers in
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
  state.counters["GFLOPS"] =
      benchmark::Counter(2.0 * size * size * size * 1e-9,
                         benchmark::Counter::kIsIterationInvariantRate);
}

template <typename Scalar>
void RegisterPrecision() {
  const std::string precision = PrecisionName<Scalar>();
  for (const Shape& shape : kShapes) {
    for (int n : kPatternCounts) {
      for (int threads : kThreadCounts) {
        benchmark::RegisterBenchmark(
            absl::StrFormat("TrainCycle/%s/%s/N:%d/threads:%d", precision,
                            ShapeName(shape), n, threads)
                .c_str(),
            BM_TrainCycle<Scalar>, shape, n, threads)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
      }
    }
  }
}

void RegisterDeep() {
  for (const DeepShape& shape : kDeepShapes) {
    for (int threads : kThreadCounts) {
      benchmark::RegisterBenchmark(
          absl::StrFormat("DeepCycle/float/%s/N:%d/mb:%d/threads:%d",
                          DeepShapeName(shape), shape.rows, shape.minibatches,
                          threads)
              .c_str(),
          BM_DeepCycle<float>, shape, threads)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    }
  }
}

void RegisterAll() {
  RegisterPrecision<float>();
  RegisterPrecision<double>();
  RegisterDeep();
  for (const Shape& shape : kShapes) {
    for (int n : kPatternCounts) {
      benchmark::RegisterBenchmark(
          absl::StrFormat("Forward/Mlp/float/%s/N:%d", ShapeName(shape), n)
              .c_str(),
          BM_ForwardMlp<float>, shape, n)
          ->UseRealTime()
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(
          absl::StrFormat("Forward/EvaluateNetwork/double/%s/N:%d",
                          ShapeName(shape), n)
              .c_str(),
          BM_ForwardEvaluateNetwork, shape, n)
          ->UseRealTime()
          ->Unit(benchmark::kMicrosecond);
    }
  }
  benchmark::RegisterBenchmark(
      absl::StrFormat("GemmPeak/float/%d", kPeakGemmSize).c_str(),
      BM_GemmPeak<float>, kPeakGemmSize)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(
      absl::StrFormat("GemmPeak/double/%d", kPeakGemmSize).c_str(),
      BM_GemmPeak<double>, kPeakGemmSize)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
}

}  // namespace
}  // namespace roboemu

int main(int argc, char** argv) {
  roboemu::TuneProcess();  // as the server runs
  roboemu::RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

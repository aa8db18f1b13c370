// Benchmarks of one batch training cycle (docs/model.md §8), the forward pass
// alone and the single-core GEMM peak. bench/README.md says what is measured
// and how the flops are counted; bench/run_training_bench.sh compares the
// results with the PyTorch and FANN peers.
//
// Names (the runner parses them):
//   TrainCycle/<float|double>/<I-H-O>/N:<patterns>/threads:<T>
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
#include "core/base/random.h"
#include "core/base/thread_pool.h"
#include "core/nn/batch_gradient.h"
#include "core/nn/mlp.h"
#include "core/nn/network.h"
#include "core/nn/pattern_source.h"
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

void RegisterAll() {
  RegisterPrecision<float>();
  RegisterPrecision<double>();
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
  roboemu::RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

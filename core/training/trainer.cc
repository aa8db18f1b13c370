#include "core/training/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"
#include "core/base/thread_pool.h"
#include "core/nn/batch_gradient.h"
#include "core/nn/deep_mlp.h"
#include "core/nn/mlp.h"
#include "core/training/checkpoint.h"
#include "core/training/levenberg_marquardt.h"
#include "core/training/metrics.h"
#include "core/training/optimizer.h"

namespace roboemu {
namespace {

absl::Status OutOfRange(const char* field, const std::string& rule,
                        const std::string& value) {
  return absl::InvalidArgumentError(
      absl::StrFormat("training.%s: must be %s, got %s", field, rule, value));
}

absl::Status CheckInt(const char* field, int64_t value, int64_t lo,
                      int64_t hi) {
  if (value < lo || value > hi) {
    return OutOfRange(field, absl::StrFormat("in [%d, %d]", lo, hi),
                      absl::StrFormat("%d", value));
  }
  return absl::OkStatus();
}

// Checks lo <= value <= hi (or lo < value when lo_open), value finite.
absl::Status CheckReal(const char* field, double value, double lo, double hi,
                       bool lo_open = false, bool hi_open = false) {
  const bool ok = std::isfinite(value) &&
                  (lo_open ? value > lo : value >= lo) &&
                  (hi_open ? value < hi : value <= hi);
  if (!ok) {
    std::string rule;
    if (std::isinf(hi)) {
      rule = absl::StrFormat("%s %g", lo_open ? ">" : ">=", lo);
    } else {
      rule = absl::StrFormat("in %s%g, %g%s", lo_open ? "(" : "[", lo, hi,
                             hi_open ? ")" : "]");
    }
    return OutOfRange(field, rule, absl::StrFormat("%g", value));
  }
  return absl::OkStatus();
}

constexpr double kInf = std::numeric_limits<double>::infinity();

double RmsPctFromError(double error_sum, int patterns, int outputs) {
  // A diverged run (E not finite) is infinitely bad, never "on target".
  if (!std::isfinite(error_sum)) return kInf;
  // E = 1/2 sum e^2, so mean e^2 = 2 E / (P * outputs) (docs/model.md §7).
  return 100.0 * std::sqrt(std::max(0.0, 2.0 * error_sum) /
                           (static_cast<double>(patterns) * outputs));
}

// One training run (see Train()) of a Network: Mlp<Scalar> for one hidden
// layer (its tuned kernels), DeepMlp<Scalar> for more. Both meet
// BatchGradient's interface (core/nn/batch_gradient.h), so everything but
// Levenberg-Marquardt (Mlp<double> only, see ValidateTrainingOptions) is
// the same code.
template <typename Network>
class Run {
 public:
  using Scalar = typename Network::Scalar;

  // `state` holds the initial weights, or, when `resumed`, a whole state
  // from a checkpoint. `network` has the source's and the options' shape.
  Run(const PatternSource& source, const TrainingOptions& options,
      ThreadPool* pool, PatternSet train, PatternSet test, TrainerState state,
      bool resumed, Network network)
      : source_(source),
        options_(options),
        pool_(pool),
        train_(std::move(train)),
        test_(std::move(test)),
        resumed_(resumed),
        readout_(source.readout()),
        num_measured_(readout_ != nullptr ? readout_->num_measured()
                                          : network.num_outputs()),
        state_(std::move(state)),
        net_(std::move(network)),
        train_batch_(net_, train_, options.chunk_size, pool,
                     options.max_threads),
        test_batch_(net_, test_, options.chunk_size, pool,
                    options.max_threads) {
    const int n = net_.num_parameters();
    gradient_sum_.resize(n);
    backup_weights_.resize(n);
    backup_gradient_.resize(n);
    step_.resize(n);
    if (options_.algorithm == Algorithm::kOnlineFresh ||
        options_.algorithm == Algorithm::kOnlineCycled) {
      online_workspace_ = typename Network::Workspace(net_, 1);
      online_gradient_.resize(n);
    }
    if constexpr (std::is_same_v<Network, Mlp<double>>) {
      if (options_.algorithm == Algorithm::kLevenbergMarquardt) {
        lm_ = std::make_unique<LevenbergMarquardt>(net_, train_);
      }
    }
  }

  TrainingResult Execute(const TrainingHooks& hooks) {
    const ProgressCallback& progress = hooks.progress;
    const std::atomic<bool>* stop = hooks.stop;
    const auto start = std::chrono::steady_clock::now();
    // A resumed run counts the time before its checkpoint too.
    const double elapsed_before = state_.elapsed_seconds;
    auto elapsed = [&start, elapsed_before] {
      return elapsed_before + std::chrono::duration<double>(
                                  std::chrono::steady_clock::now() - start)
                                  .count();
    };
    if (!resumed_) InitializeState();
    TrainingResult result;
    // The checkpoint's cycle was reported by the run that took it.
    int64_t last_reported = resumed_ ? state_.cycle : -1;
    CycleReport report;
    while (true) {
      if (options_.target_rms_pct > 0.0 &&
          TrainRms(MeasuredError()) <= options_.target_rms_pct) {
        result.stop_reason = StopReason::kTargetReached;
        break;
      }
      if (state_.cycle >= options_.max_cycles) {
        result.stop_reason = StopReason::kMaxCycles;
        break;
      }
      if (stop != nullptr && stop->load()) {
        result.stop_reason = StopReason::kStopRequested;
        break;
      }
      if (options_.max_seconds > 0.0 && elapsed() >= options_.max_seconds) {
        result.stop_reason = StopReason::kTimeLimit;
        break;
      }
      report = CycleReport();
      RunCycle(&report);
      ++state_.cycle;
      if (MeasuredError() < state_.best_error) {
        state_.best_error = MeasuredError();
        state_.best_weights = state_.weights;
      }
      if (state_.cycle % options_.report_every == 0) {
        Report(&report, elapsed(), progress, &result);
        last_reported = state_.cycle;
      }
      if (options_.checkpoint_every > 0 && hooks.checkpoint &&
          state_.cycle % options_.checkpoint_every == 0) {
        state_.elapsed_seconds = elapsed();
        hooks.checkpoint(state_.cycle,
                         EncodeCheckpoint(options_, source_.num_inputs(),
                                          source_.num_outputs(), state_));
      }
    }
    if (last_reported != state_.cycle) {
      Report(&report, elapsed(), progress, &result);
    }

    // The result describes the best weights seen.
    result.cycles = state_.cycle;
    result.network.num_inputs = net_.num_inputs();
    result.network.hidden_units = net_.hidden_units();
    result.network.num_outputs = net_.num_outputs();
    result.network.hidden_layers = options_.hidden_layers;
    result.network.weights = state_.best_weights;
    result.train_rms_pct = TrainRms(state_.best_error);
    net_.SetParameters(state_.best_weights);
    if (test_.size() > 0) {
      MatrixXd outputs;
      test_batch_.Outputs(net_, &outputs);
      const MatrixXd* reference = &test_.targets;
      if (readout_ != nullptr) {
        MatrixXd measured;
        readout_->Read(outputs, &measured);
        outputs = std::move(measured);
        reference = &test_.measured;
      }
      result.test_rms_pct = RmsPct(*reference, outputs);
      result.test_rms_pct_per_output = RmsPctPerOutput(*reference, outputs);
    } else {
      result.test_rms_pct = std::numeric_limits<double>::quiet_NaN();
      result.test_rms_pct_per_output =
          VectorXd::Constant(num_measured_, result.test_rms_pct);
    }
    result.elapsed_seconds = elapsed();
    return result;
  }

 private:
  // rms_pct on the training set from a measured error (MeasuredError()).
  double TrainRms(double error_sum) const {
    return RmsPctFromError(error_sum, train_.size(), num_measured_);
  }

  // What the run reports, stops on and keeps the best weights by: E at
  // state_.weights without a readout; else half the summed squared error of
  // the readout there, from the last forward pass at those weights or a new
  // one.
  double MeasuredError() {
    if (readout_ == nullptr) return state_.error;
    if (measured_weights_.size() != state_.weights.size() ||
        measured_weights_ != state_.weights) {
      net_.SetParameters(state_.weights);
      train_batch_.ErrorWithReadout(net_, *readout_, train_.measured,
                                    &measured_error_);
      measured_weights_ = state_.weights;
    }
    return measured_error_;
  }

  int NumHiddenParams() const { return net_.num_hidden_layer_parameters(); }

  // E and mean gradient at state_.weights.
  void EvaluateWithGradient() {
    net_.SetParameters(state_.weights);
    state_.error = train_batch_.Compute(net_, 0, train_.size(), &gradient_sum_);
    state_.gradient = gradient_sum_ / static_cast<double>(train_.size());
  }

  // E at state_.weights, forward only (and, with a readout, the measured
  // error in the same pass).
  void EvaluateError() {
    net_.SetParameters(state_.weights);
    if (readout_ == nullptr) {
      state_.error = train_batch_.Error(net_);
      return;
    }
    state_.error = train_batch_.ErrorWithReadout(
        net_, *readout_, train_.measured, &measured_error_);
    measured_weights_ = state_.weights;
  }

  bool UsesBatchGradient() const {
    return options_.algorithm == Algorithm::kBatch ||
           options_.algorithm == Algorithm::kRprop ||
           (options_.algorithm == Algorithm::kAdam &&
            options_.adam_minibatches == 1);
  }

  void InitializeState() {
    const int n = net_.num_parameters();
    state_.gd.rate_hidden = options_.learning_rate_hidden;
    state_.gd.rate_output = options_.learning_rate_output;
    state_.gd.velocity = VectorXd::Zero(n);
    state_.rprop.step = VectorXd::Constant(n, options_.rprop_initial_step);
    state_.rprop.previous_gradient = VectorXd::Zero(n);
    state_.rprop.previous_update = VectorXd::Zero(n);
    state_.adam.m = VectorXd::Zero(n);
    state_.adam.v = VectorXd::Zero(n);
    state_.lm.damping = options_.lm_initial_damping;
    state_.gradient = VectorXd::Zero(n);
    EvaluateWithGradient();
    state_.best_weights = state_.weights;
    state_.best_error = MeasuredError();
    state_.gd.stall_reference_error = state_.error;
    state_.gd.stall_start_cycle = 0;
  }

  void RunCycle(CycleReport* report) {
    if (state_.gd.noise_pending) AddNoise(report);
    switch (options_.algorithm) {
      case Algorithm::kOnlineFresh:
      case Algorithm::kOnlineCycled:
      case Algorithm::kBatch:
        GradientDescentCycle(report);
        break;
      case Algorithm::kRprop:
        RpropUpdate(options_, state_.error, state_.gradient, &state_.rprop,
                    state_.weights);
        EvaluateWithGradient();
        break;
      case Algorithm::kAdam:
        AdamCycle();
        break;
      case Algorithm::kLevenbergMarquardt:
        LevenbergMarquardtCycle();
        break;
    }
    CheckStall();
  }

  // One pass of online updates (one per pattern) over `inputs` (augmented
  // with a row of ones) and `targets`.
  void OnlinePass(const MatrixX<Scalar>& inputs,
                  const MatrixX<Scalar>& targets) {
    const int nh = NumHiddenParams();
    const int n = net_.num_parameters();
    auto& gd = state_.gd;
    for (int p = 0; p < inputs.cols(); ++p) {
      net_.SetParameters(state_.weights);
      net_.Gradient(inputs.col(p), targets.col(p), &online_workspace_,
                    online_gradient_.data());
      gradient_sum_ = online_gradient_.template cast<double>();
      step_.head(nh) = -gd.rate_hidden * gradient_sum_.head(nh);
      step_.tail(n - nh) = -gd.rate_output * gradient_sum_.tail(n - nh);
      if (options_.momentum != 0.0) step_ += options_.momentum * gd.velocity;
      state_.weights += step_;
      gd.velocity = step_;
    }
  }

  // Seed options en1v1-en1v10: online or batch step, then adaptive rates,
  // reversal of a step that raised E (docs/model.md §8).
  void GradientDescentCycle(CycleReport* report) {
    auto& gd = state_.gd;
    const double error_before = state_.error;
    backup_weights_ = state_.weights;
    const bool batch = options_.algorithm == Algorithm::kBatch;
    if (batch) {
      backup_gradient_ = state_.gradient;
      GradientDescentStep(gd, options_.momentum, NumHiddenParams(),
                          state_.gradient, step_);
      state_.weights += step_;
      EvaluateWithGradient();
    } else {
      if (options_.algorithm == Algorithm::kOnlineFresh) {
        // As many patterns as the training set was asked for (a source may
        // return more columns than asked).
        source_.Draw(options_.training_patterns, state_.rng, &fresh_);
        fresh_inputs_.resize(fresh_.inputs.rows() + 1, fresh_.inputs.cols());
        fresh_inputs_.topRows(fresh_.inputs.rows()) =
            fresh_.inputs.template cast<Scalar>();
        fresh_inputs_.bottomRows(1).setOnes();
        fresh_targets_ = fresh_.targets.template cast<Scalar>();
        OnlinePass(fresh_inputs_, fresh_targets_);
      } else {
        OnlinePass(train_batch_.inputs(), train_batch_.targets());
      }
      EvaluateError();
    }
    // A non-finite E (divergence) counts as a rise.
    const bool raised = !(state_.error <= error_before);
    const bool lowered = state_.error < error_before;
    if (raised && options_.reverse_bad_steps) {
      state_.weights = backup_weights_;
      state_.error = error_before;
      if (batch) state_.gradient = backup_gradient_;
      gd.velocity.setZero();
      gd.rate_hidden *= options_.rate_decrease;
      gd.rate_output *= options_.rate_decrease;
      report->step_reversed = true;
      return;
    }
    if (options_.adaptive_rates) {
      const double factor = raised    ? options_.rate_decrease
                            : lowered ? options_.rate_increase
                                      : 1.0;
      gd.rate_hidden *= factor;
      gd.rate_output *= factor;
    }
    if (batch) gd.velocity = step_;
  }

  void AdamCycle() {
    const double rate = AdamLearningRate(options_, state_.cycle);
    if (options_.adam_minibatches == 1) {
      AdamUpdate(options_, rate, state_.gradient, &state_.adam, state_.weights);
      EvaluateWithGradient();
      return;
    }
    const int p = train_.size();
    const int m = options_.adam_minibatches;
    for (int b = 0; b < m; ++b) {
      const int begin = static_cast<int>(int64_t{p} * b / m);
      const int end = static_cast<int>(int64_t{p} * (b + 1) / m);
      if (end <= begin) continue;
      net_.SetParameters(state_.weights);
      train_batch_.Compute(net_, begin, end, &gradient_sum_);
      gradient_sum_ /= static_cast<double>(end - begin);
      AdamUpdate(options_, rate, gradient_sum_, &state_.adam, state_.weights);
    }
    EvaluateError();
  }

  // One accepted Levenberg-Marquardt step, or none if the damping reached
  // its maximum without lowering E. E never rises.
  void LevenbergMarquardtCycle() {
    if constexpr (std::is_same_v<Network, Mlp<double>>) {
      net_.SetParameters(state_.weights);
      const double error = lm_->Linearize(net_, pool_, options_.max_threads);
      double& damping = state_.lm.damping;
      while (true) {
        if (lm_->SolveStep(damping, &step_)) {
          backup_weights_ = state_.weights + step_;
          net_.SetParameters(backup_weights_);
          const double trial = train_batch_.Error(net_);
          if (trial < error) {  // false for NaN
            state_.weights = backup_weights_;
            state_.error = trial;
            damping = std::max(damping * options_.lm_damping_decrease, 1e-15);
            return;
          }
        }
        if (damping >= options_.lm_max_damping) {
          state_.error = error;
          return;
        }
        damping = std::min(damping * options_.lm_damping_increase,
                           options_.lm_max_damping);
      }
    }
  }

  // en1v10: once E has stalled (not improved by stall_relative_improvement
  // for stall_cycles cycles) the next cycle starts by adding Gaussian noise
  // to every weight. Deferring it to the next cycle means every cycle-end E
  // is reported, so the best weights (kept in the state) are the best seen.
  void CheckStall() {
    if (!options_.weight_noise) return;
    auto& gd = state_.gd;
    const int64_t cycles_done = state_.cycle + 1;
    if (state_.error < gd.stall_reference_error *
                           (1.0 - options_.stall_relative_improvement)) {
      gd.stall_reference_error = state_.error;
      gd.stall_start_cycle = cycles_done;
      return;
    }
    if (cycles_done - gd.stall_start_cycle >= options_.stall_cycles) {
      gd.noise_pending = true;
    }
  }

  void AddNoise(CycleReport* report) {
    auto& gd = state_.gd;
    gd.noise_pending = false;
    for (Eigen::Index i = 0; i < state_.weights.size(); ++i) {
      state_.weights(i) += options_.noise_scale * StandardNormal(state_.rng);
    }
    gd.velocity.setZero();
    if (UsesBatchGradient()) {
      EvaluateWithGradient();
    } else {
      EvaluateError();
    }
    state_.rprop.previous_error = kInf;
    gd.stall_reference_error = state_.error;
    gd.stall_start_cycle = state_.cycle;
    report->noise_applied = true;
  }

  void Report(CycleReport* report, double elapsed,
              const ProgressCallback& progress, TrainingResult* result) {
    report->cycle = state_.cycle;
    report->train_rms_pct = TrainRms(MeasuredError());
    report->test_rms_pct = std::numeric_limits<double>::quiet_NaN();
    if (options_.evaluate_test_at_reports && test_.size() > 0) {
      net_.SetParameters(state_.weights);
      double test_error = 0.0;
      if (readout_ == nullptr) {
        test_error = test_batch_.Error(net_);
      } else {
        test_batch_.ErrorWithReadout(net_, *readout_, test_.measured,
                                     &test_error);
      }
      report->test_rms_pct =
          RmsPctFromError(test_error, test_.size(), num_measured_);
    }
    switch (options_.algorithm) {
      case Algorithm::kAdam:
        report->learning_rate_hidden = report->learning_rate_output =
            AdamLearningRate(options_, state_.cycle);
        break;
      case Algorithm::kLevenbergMarquardt:
        report->learning_rate_hidden = report->learning_rate_output =
            state_.lm.damping;
        break;
      case Algorithm::kRprop:
        report->learning_rate_hidden = report->learning_rate_output =
            state_.rprop.step.mean();
        break;
      default:
        report->learning_rate_hidden = state_.gd.rate_hidden;
        report->learning_rate_output = state_.gd.rate_output;
    }
    report->elapsed_seconds = elapsed;
    result->curve.push_back(*report);
    if (progress) progress(*report);
  }

  // Constant after construction.
  const PatternSource& source_;  // Not owned.
  const TrainingOptions options_;
  ThreadPool* const pool_;  // Not owned; may be null.
  const PatternSet train_;
  const PatternSet test_;
  const bool resumed_;                  // state_ came from a checkpoint
  const OutputReadout* const readout_;  // the source's; may be null
  const int num_measured_;  // values per pattern the error measure compares

  TrainerState state_;
  // The network the batch evaluators and updates run on; its parameters
  // are set from state_ before each use.
  Network net_;
  BatchGradient<Network> train_batch_;
  BatchGradient<Network> test_batch_;
  // The online algorithms' one-pattern scratch.
  typename Network::Workspace online_workspace_;
  VectorX<Scalar> online_gradient_;
  std::unique_ptr<LevenbergMarquardt> lm_;  // kLevenbergMarquardt only
  // Scratch, sized once.
  VectorXd gradient_sum_;
  VectorXd backup_weights_;
  VectorXd backup_gradient_;
  VectorXd step_;
  // MeasuredError()'s cache: the measured error at measured_weights_.
  double measured_error_ = 0.0;
  VectorXd measured_weights_;
  PatternSet fresh_;
  MatrixX<Scalar> fresh_inputs_;
  MatrixX<Scalar> fresh_targets_;
};

// Runs the options' network in precision Scalar.
template <typename Scalar>
TrainingResult RunTraining(const PatternSource& source,
                           const TrainingOptions& options, ThreadPool* pool,
                           PatternSet train, PatternSet test,
                           TrainerState state, bool resumed,
                           const TrainingHooks& hooks) {
  const int inputs = source.num_inputs();
  const int outputs = source.num_outputs();
  if (options.hidden_layers == 1) {
    Run<Mlp<Scalar>> run(source, options, pool, std::move(train),
                         std::move(test), std::move(state), resumed,
                         Mlp<Scalar>(inputs, options.hidden_units, outputs));
    return run.Execute(hooks);
  }
  Run<DeepMlp<Scalar>> run(source, options, pool, std::move(train),
                           std::move(test), std::move(state), resumed,
                           DeepMlp<Scalar>(inputs, options.hidden_units,
                                           options.hidden_layers, outputs));
  return run.Execute(hooks);
}

}  // namespace

absl::Status ValidateTrainingOptions(const TrainingOptions& o) {
  switch (o.algorithm) {
    case Algorithm::kOnlineFresh:
    case Algorithm::kOnlineCycled:
    case Algorithm::kBatch:
    case Algorithm::kRprop:
    case Algorithm::kAdam:
    case Algorithm::kLevenbergMarquardt:
      break;
    default:
      return OutOfRange("algorithm", "a known algorithm",
                        absl::StrFormat("%d", static_cast<int>(o.algorithm)));
  }
  if (o.precision != Precision::kFloat && o.precision != Precision::kDouble) {
    return OutOfRange("precision", "kFloat or kDouble",
                      absl::StrFormat("%d", static_cast<int>(o.precision)));
  }
  const int64_t kMaxPatterns = 10'000'000;
  RETURN_IF_ERROR(CheckInt("hidden_units", o.hidden_units, 1, 4096));
  RETURN_IF_ERROR(CheckInt("hidden_layers", o.hidden_layers, 1, 4));
  if (o.hidden_layers > 1 && (o.algorithm == Algorithm::kOnlineFresh ||
                              o.algorithm == Algorithm::kOnlineCycled ||
                              o.algorithm == Algorithm::kLevenbergMarquardt)) {
    return OutOfRange("hidden_layers",
                      "1 for the online and Levenberg-Marquardt algorithms",
                      absl::StrFormat("%d", o.hidden_layers));
  }
  RETURN_IF_ERROR(
      CheckInt("training_patterns", o.training_patterns, 1, kMaxPatterns));
  RETURN_IF_ERROR(CheckInt("test_patterns", o.test_patterns, 0, kMaxPatterns));
  RETURN_IF_ERROR(
      CheckReal("hidden_init_scale", o.hidden_init_scale, 0, kInf, true));
  RETURN_IF_ERROR(CheckReal("output_init_range", o.output_init_range, 0, kInf));
  RETURN_IF_ERROR(
      CheckReal("learning_rate_hidden", o.learning_rate_hidden, 0, kInf));
  RETURN_IF_ERROR(
      CheckReal("learning_rate_output", o.learning_rate_output, 0, kInf));
  RETURN_IF_ERROR(CheckReal("rate_increase", o.rate_increase, 1, kInf));
  RETURN_IF_ERROR(CheckReal("rate_decrease", o.rate_decrease, 0, 1, true));
  RETURN_IF_ERROR(CheckReal("momentum", o.momentum, 0, 1, false, true));
  RETURN_IF_ERROR(CheckInt("stall_cycles", o.stall_cycles, 1, 1'000'000'000));
  RETURN_IF_ERROR(CheckReal("stall_relative_improvement",
                            o.stall_relative_improvement, 0, 1, false, true));
  RETURN_IF_ERROR(CheckReal("noise_scale", o.noise_scale, 0, kInf));
  RETURN_IF_ERROR(
      CheckReal("adam_learning_rate", o.adam_learning_rate, 0, kInf, true));
  RETURN_IF_ERROR(CheckReal("adam_beta1", o.adam_beta1, 0, 1, false, true));
  RETURN_IF_ERROR(CheckReal("adam_beta2", o.adam_beta2, 0, 1, false, true));
  RETURN_IF_ERROR(CheckReal("adam_epsilon", o.adam_epsilon, 0, kInf, true));
  RETURN_IF_ERROR(CheckReal("adam_decay", o.adam_decay, 0, 1, true));
  RETURN_IF_ERROR(
      CheckInt("adam_decay_cycles", o.adam_decay_cycles, 1, 1'000'000'000));
  RETURN_IF_ERROR(
      CheckReal("adam_min_learning_rate", o.adam_min_learning_rate, 0, kInf));
  RETURN_IF_ERROR(
      CheckInt("adam_minibatches", o.adam_minibatches, 1, o.training_patterns));
  RETURN_IF_ERROR(
      CheckReal("rprop_initial_step", o.rprop_initial_step, 0, kInf, true));
  RETURN_IF_ERROR(CheckReal("rprop_increase", o.rprop_increase, 1, kInf));
  RETURN_IF_ERROR(
      CheckReal("rprop_decrease", o.rprop_decrease, 0, 1, true, true));
  RETURN_IF_ERROR(
      CheckReal("rprop_min_step", o.rprop_min_step, 0, o.rprop_initial_step));
  RETURN_IF_ERROR(CheckReal("rprop_max_step", o.rprop_max_step,
                            o.rprop_initial_step, kInf));
  RETURN_IF_ERROR(
      CheckReal("lm_initial_damping", o.lm_initial_damping, 0, kInf, true));
  RETURN_IF_ERROR(
      CheckReal("lm_damping_increase", o.lm_damping_increase, 1, kInf, true));
  RETURN_IF_ERROR(CheckReal("lm_damping_decrease", o.lm_damping_decrease, 0, 1,
                            true, true));
  RETURN_IF_ERROR(CheckReal("lm_max_damping", o.lm_max_damping,
                            o.lm_initial_damping, kInf));
  RETURN_IF_ERROR(CheckInt("max_cycles", o.max_cycles, 0,
                           std::numeric_limits<int64_t>::max()));
  RETURN_IF_ERROR(CheckReal("target_rms_pct", o.target_rms_pct, 0, kInf));
  RETURN_IF_ERROR(CheckReal("max_seconds", o.max_seconds, 0, kInf));
  RETURN_IF_ERROR(CheckInt("chunk_size", o.chunk_size, 1, 1 << 20));
  RETURN_IF_ERROR(CheckInt("max_threads", o.max_threads, 0, 1024));
  RETURN_IF_ERROR(CheckInt("report_every", o.report_every, 1, 1'000'000'000));
  RETURN_IF_ERROR(CheckInt("checkpoint_every", o.checkpoint_every, 0,
                           std::numeric_limits<int64_t>::max()));
  return absl::OkStatus();
}

absl::StatusOr<TrainingResult> Train(const PatternSource& source,
                                     const TrainingOptions& options,
                                     ThreadPool* pool,
                                     const TrainingHooks& hooks) {
  RETURN_IF_ERROR(ValidateTrainingOptions(options));
  if (source.num_inputs() < 1 || source.num_outputs() < 1) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "source: must have >= 1 inputs and outputs, got %d and %d",
        source.num_inputs(), source.num_outputs()));
  }
  // Draw order from the job's Rng (docs/model.md §8 reproducibility): training
  // set, test set, initial weights, then per-cycle draws (fresh patterns,
  // noise).
  TrainerState state;
  state.rng.seed(options.seed);
  PatternSet train;
  PatternSet test;
  source.Draw(options.training_patterns, state.rng, &train);
  if (options.test_patterns > 0) {
    source.Draw(options.test_patterns, state.rng, &test);
  } else {
    test.inputs.resize(source.num_inputs(), 0);
    test.targets.resize(source.num_outputs(), 0);
  }
  if (train.size() < options.adam_minibatches) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "training.adam_minibatches: must be <= the %d training patterns the "
        "source returned, got %d",
        train.size(), options.adam_minibatches));
  }
  state.weights = InitialNetworkWeights(
      source.num_inputs(), options.hidden_units, options.hidden_layers,
      source.num_outputs(), options.hidden_init_scale,
      options.output_init_range, state.rng);
  const bool resumed = !hooks.resume_from.empty();
  if (resumed) {
    // The pattern sets are redrawn above; everything else, the Rng
    // included, continues from the checkpoint.
    RETURN_IF_ERROR(DecodeCheckpoint(
        hooks.resume_from, options, source.num_inputs(), source.num_outputs(),
        static_cast<int>(state.weights.size()), &state));
  }
  // Levenberg-Marquardt always runs in double: J^T J in float loses the
  // digits the damped solve needs.
  const bool use_double = options.precision == Precision::kDouble ||
                          options.algorithm == Algorithm::kLevenbergMarquardt;
  if (use_double) {
    return RunTraining<double>(source, options, pool, std::move(train),
                               std::move(test), std::move(state), resumed,
                               hooks);
  }
  return RunTraining<float>(source, options, pool, std::move(train),
                            std::move(test), std::move(state), resumed, hooks);
}

absl::StatusOr<TrainingResult> Train(const PatternSource& source,
                                     const TrainingOptions& options,
                                     ThreadPool* pool,
                                     const ProgressCallback& progress,
                                     const std::atomic<bool>* stop) {
  TrainingHooks hooks;
  hooks.progress = progress;
  hooks.stop = stop;
  return Train(source, options, pool, hooks);
}

}  // namespace roboemu

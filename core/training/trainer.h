// One trainer for every algorithm of docs/model.md §8 and the algorithms beyond
// it.
//
// Train() is a blocking call: it builds the network, draws the pattern sets
// from `source` with the job's seed, runs cycles until a stopping rule fires
// and returns the best weights seen. It never knows a server exists: progress
// goes through a callback and a cooperative stop flag is read every cycle.
// Train() is thread-safe: concurrent calls share `pool` and nothing else.
#ifndef ROBOEMU_CORE_TRAINING_TRAINER_H_
#define ROBOEMU_CORE_TRAINING_TRAINER_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/base/eigen.h"
#include "core/nn/network.h"
#include "core/nn/pattern_source.h"

namespace roboemu {

class ThreadPool;

enum class Algorithm {
  kOnlineFresh,   // one update per freshly drawn pattern (en1v1, en1v2)
  kOnlineCycled,  // one update per pattern of a fixed, cycled set (en1v3)
  kBatch,         // one update per cycle from the whole-set gradient (en1v4+)
  kRprop,         // iRprop+ (Igel & Huesken 2000), batch
  kAdam,          // Adam (Kingma & Ba 2015), batch
  kLevenbergMarquardt,  // damped Gauss-Newton on the whole set
};

enum class Precision { kFloat, kDouble };

// Every option of the trainer. Defaults are those of plain batch gradient
// descent on the seed's network; the presets (core/emulator/presets.h) set the
// rest.
struct TrainingOptions {
  Algorithm algorithm = Algorithm::kBatch;
  Precision precision = Precision::kFloat;

  // Network shape: hidden_layers tanh hidden layers of hidden_units each,
  // linear outputs (docs/model.md §6 has one hidden layer).
  int hidden_units = 40;
  // In [1, 4]. Above 1 only kBatch, kRprop and kAdam can train the network.
  int hidden_layers = 1;
  // Training-set size P; a cycle is P pattern presentations (docs/model.md §8).
  int training_patterns = 400;
  // Fresh test patterns from the same range (docs/model.md §7).
  int test_patterns = 1000;
  uint64_t seed = 1;

  // Initial weights: Nguyen-Widrow for each hidden layer times this factor
  // (above 1 gives the "sharper" start), uniform in +/-output_init_range for
  // the output layer (InitialNetworkWeights, core/nn/deep_mlp.h).
  double hidden_init_scale = 1.0;
  double output_init_range = 0.1;

  // Gradient descent family (online and batch). Batch rates apply to the
  // gradient of E averaged over the set (E of the report's eq. 3.1 per
  // pattern).
  double learning_rate_hidden = 0.05;
  double learning_rate_output = 0.05;  // equal to hidden unless en1v5+
  bool adaptive_rates = false;         // en1v6
  double rate_increase = 1.05;         // factor after a cycle that lowers E
  double rate_decrease = 0.7;          // factor after one that raises E
  bool reverse_bad_steps = false;      // en1v7: undo a cycle that raises E
  double momentum = 0.0;               // en1v8
  // en1v10: noise on a stall. E is "stalled" when it has not improved by
  // stall_relative_improvement over the last stall_cycles cycles.
  bool weight_noise = false;
  int stall_cycles = 200;
  double stall_relative_improvement = 1e-3;
  double noise_scale = 0.01;  // std-dev of the Gaussian noise, per weight

  // Adam.
  double adam_learning_rate = 1e-3;
  double adam_beta1 = 0.9;
  double adam_beta2 = 0.999;
  double adam_epsilon = 1e-8;
  // Learning rate times decay^(cycle / decay_cycles), floored at min rate.
  double adam_decay = 1.0;
  int adam_decay_cycles = 1000;
  double adam_min_learning_rate = 0.0;
  // Mini-batches per cycle (1 = full batch).
  int adam_minibatches = 1;

  // iRprop+.
  double rprop_initial_step = 0.01;
  double rprop_increase = 1.2;
  double rprop_decrease = 0.5;
  double rprop_min_step = 1e-8;
  double rprop_max_step = 1.0;

  // Levenberg-Marquardt.
  double lm_initial_damping = 1e-3;
  double lm_damping_increase = 10.0;
  double lm_damping_decrease = 0.1;
  double lm_max_damping = 1e10;

  // Stopping rules; whichever fires first. 0 disables the last two.
  int64_t max_cycles = 1000;
  double target_rms_pct = 0.0;  // stop when training rms_pct <= target
  double max_seconds = 0.0;     // wall-clock limit

  // Compute layout. A cycle's patterns are split into chunks of this many;
  // each chunk's gradient is summed in chunk order whatever the pool size.
  int chunk_size = 256;
  // This job's share of the shared pool: at most this many threads work on
  // its chunks at once (0 = the whole pool). Results do not depend on it.
  int max_threads = 0;
  // Progress callback every report_every cycles (and after the last).
  int report_every = 1;
  // Test-set rms_pct is computed at each report.
  bool evaluate_test_at_reports = true;
  // Every this many cycles the run hands a checkpoint to
  // TrainingHooks::checkpoint (0 = never).
  int64_t checkpoint_every = 0;
};

// Returns OK if every field is in range, else InvalidArgument naming it, e.g.
// "training.hidden_units: must be in [1, 4096], got 0".
absl::Status ValidateTrainingOptions(const TrainingOptions& options);

// One point of the error curve.
struct CycleReport {
  int64_t cycle = 0;                  // cycles completed
  double train_rms_pct = 0.0;         // docs/model.md §7 on the training set
  double test_rms_pct = 0.0;          // on the test set (NaN if not evaluated)
  double learning_rate_hidden = 0.0;  // current rates (Adam: its rate;
  double learning_rate_output = 0.0;  // LM: the damping)
  double elapsed_seconds = 0.0;
  bool noise_applied = false;  // en1v10 added noise this cycle
  bool step_reversed = false;  // en1v7 undid this cycle
  // A controller run's (core/controller/controller_trainer.h): the batch
  // cost and the validation set's success and collision rates; 0 here.
  double cost = 0.0;
  double success_rate = 0.0;
  double collision_rate = 0.0;
};

enum class StopReason {
  kMaxCycles,
  kTargetReached,
  kTimeLimit,
  kStopRequested
};

struct TrainingResult {
  // The best weights seen (lowest training E, or measured error with a
  // readout).
  NetworkWeights network;
  int64_t cycles = 0;
  double train_rms_pct = 0.0;  // of `network` on the training set
  double test_rms_pct = 0.0;   // of `network` on the test set
  VectorXd test_rms_pct_per_output;
  double elapsed_seconds = 0.0;
  StopReason stop_reason = StopReason::kMaxCycles;
  std::vector<CycleReport> curve;  // every report, in order
};

using ProgressCallback = std::function<void(const CycleReport&)>;
using CheckpointCallback =
    std::function<void(int64_t cycle, const std::string& checkpoint)>;

// What a caller plugs into a run.
struct TrainingHooks {
  ProgressCallback progress;                // may be empty
  const std::atomic<bool>* stop = nullptr;  // may be null
  CheckpointCallback checkpoint;            // may be empty
  // Non-empty: continue the run this checkpoint was taken from (same source and
  // options) instead of starting fresh.
  std::string resume_from;
};

// Trains a network on `source`. `pool` (not owned, may be null for inline
// computation) runs the chunked gradients.
//
// Semantics fixed here (docs/model.md §8 leaves them open):
// - Draws from Rng(seed), in order: the training set (P patterns), the test
//   set, the initial weights (InitialNetworkWeights, core/nn/deep_mlp.h), then
//   per-cycle draws (kOnlineFresh's P fresh patterns, weight noise).
// - kOnlineFresh updates on fresh patterns only; its training rms_pct (and
//   the target and the best weights) are measured on the fixed training set.
// - Every cycle-end E is that of the current accepted weights; the result's
//   weights are those with the lowest such E (including the initial ones).
// - A non-finite E counts as a rise (reversal, adaptive rates), never as
//   best or on target.
// - A source with a readout (OutputReadout, core/nn/pattern_source.h): the
//   network still learns E on its targets, but every rms_pct (reported,
//   target, result) and the choice of the best weights measure the readout
//   of its outputs against the patterns' `measured` values.
// - Weight noise: after a cycle that ends a stall, the next cycle starts by
//   adding N(0, noise_scale^2) to every weight (that cycle reports
//   noise_applied); momentum is reset.
// - Levenberg-Marquardt always computes in double; a cycle is one accepted
//   step (damping raised until E falls, or up to lm_max_damping: no step).
// - CycleReport rates: kRprop reports its mean step size. `stop` (nullable) is
// read once per cycle; when it becomes true the run ends within one cycle with
// kStopRequested. Returns InvalidArgument for bad options.
// - Every count, mean and rms_pct uses the size of the sets `source` actually
//   returned (a source may return more columns than asked for).
// - Checkpoints (core/training/checkpoint.h): with checkpoint_every = k > 0 the
// run
//   calls hooks.checkpoint(c, bytes) after cycle c (and its report) whenever
//   c % k == 0. The bytes are an opaque, versioned, checksummed string with
//   the whole TrainerState; the pattern sets are not in it (they are redrawn
//   from the seed). Resuming from it (hooks.resume_from) continues with cycle
//   c + 1 and ends with weights bit-identical to the uninterrupted run; the
//   result's curve holds only the reports after c, and elapsed_seconds
//   counts the time before the checkpoint too. A checkpoint of another
//   shape, source or trajectory option gives InvalidArgument "resume_from:
//   ..."; a corrupt or truncated one gives DataLoss. The stopping rules,
//   max_threads, report_every, evaluate_test_at_reports and checkpoint_every
//   may differ between the runs.
absl::StatusOr<TrainingResult> Train(const PatternSource& source,
                                     const TrainingOptions& options,
                                     ThreadPool* pool,
                                     const TrainingHooks& hooks);

// Same as above with only a progress callback and a stop flag.
absl::StatusOr<TrainingResult> Train(const PatternSource& source,
                                     const TrainingOptions& options,
                                     ThreadPool* pool,
                                     const ProgressCallback& progress,
                                     const std::atomic<bool>* stop);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_TRAINING_TRAINER_H_

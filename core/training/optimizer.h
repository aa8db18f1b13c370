// Optimiser state and update rules of the trainer (docs/model.md §8 and
// beyond).
//
// Every algorithm keeps all of its state in one struct, so a checkpoint is
// the TrainerState below plus the options: resuming from it reproduces the
// same final weights. The update functions work on flat parameter vectors
// (NetworkWeights layout) in double and allocate nothing once the state is
// sized (checked by batch_gradient_no_malloc_test.cc and
// deep_mlp_no_malloc_test.cc).
#ifndef ROBOEMU_CORE_TRAINING_OPTIMIZER_H_
#define ROBOEMU_CORE_TRAINING_OPTIMIZER_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/base/eigen.h"
#include "core/base/random.h"
#include "core/training/trainer.h"

namespace roboemu {

// Online and batch gradient descent with the seed's options (en1v1-en1v10).
struct GradientDescentState {
  double rate_hidden = 0.0;  // current rates (adaptive: they change)
  double rate_output = 0.0;
  VectorXd velocity;  // last accepted step (momentum), zero at start
  // Weight noise (en1v10): the error to beat and the cycle it was set.
  double stall_reference_error = std::numeric_limits<double>::infinity();
  int64_t stall_start_cycle = 0;
  bool noise_pending = false;  // the next cycle starts with noise
};

// iRprop+ (Igel & Huesken 2000).
struct RpropState {
  VectorXd step;               // per-weight step sizes
  VectorXd previous_gradient;  // zeroed where the sign changed
  VectorXd previous_update;    // last weight change
  double previous_error = std::numeric_limits<double>::infinity();
};

// Adam (Kingma & Ba 2015).
struct AdamState {
  VectorXd m;     // first-moment estimate
  VectorXd v;     // second-moment estimate
  int64_t t = 0;  // updates done (bias correction)
};

// Levenberg-Marquardt.
struct LevenbergMarquardtState {
  double damping = 0.0;
};

// Everything a run needs to continue: the Rng (fresh patterns, noise), the
// current and best weights and one state per algorithm. A checkpoint
// (core/training/checkpoint.h) stores all of it.
struct TrainerState {
  Rng rng;
  int64_t cycle = 0;             // cycles completed
  double elapsed_seconds = 0.0;  // wall-clock time of the run so far
  VectorXd weights;              // current accepted weights
  double error = 0.0;            // E (eq. 3.1) summed over the training set
  VectorXd gradient;             // mean dE/dw at `weights` (batch algorithms)
  VectorXd best_weights;         // lowest training E seen
  double best_error = std::numeric_limits<double>::infinity();
  GradientDescentState gd;
  RpropState rprop;
  AdamState adam;
  LevenbergMarquardtState lm;
};

// Replaces *step with the batch gradient-descent step
//   -rate_layer * gradient + momentum * velocity
// using rate_hidden for parameters [0, num_hidden_params) and rate_output
// for the rest.
inline void GradientDescentStep(const GradientDescentState& state,
                                double momentum, int num_hidden_params,
                                const Eigen::Ref<const VectorXd>& gradient,
                                Eigen::Ref<VectorXd> step) {
  const Eigen::Index n = gradient.size();
  const Eigen::Index nh = num_hidden_params;
  step.head(nh) = -state.rate_hidden * gradient.head(nh);
  step.tail(n - nh) = -state.rate_output * gradient.tail(n - nh);
  if (momentum != 0.0) step += momentum * state.velocity;
}

// One iRprop+ update of *weights from the mean gradient at them and their
// error (Igel & Huesken 2000, Fig. 3). Zeroes gradient entries whose sign
// changed (so the next update uses the plain step).
inline void RpropUpdate(const TrainingOptions& options, double error,
                        const Eigen::Ref<const VectorXd>& gradient,
                        RpropState* state, Eigen::Ref<VectorXd> weights) {
  const bool error_rose = error > state->previous_error;
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    const double g = gradient(i);
    const double product = state->previous_gradient(i) * g;
    double update = 0.0;
    double stored_gradient = g;
    if (product > 0.0) {
      state->step(i) = std::min(state->step(i) * options.rprop_increase,
                                options.rprop_max_step);
      update = g > 0.0 ? -state->step(i) : (g < 0.0 ? state->step(i) : 0.0);
    } else if (product < 0.0) {
      state->step(i) = std::max(state->step(i) * options.rprop_decrease,
                                options.rprop_min_step);
      if (error_rose) update = -state->previous_update(i);
      stored_gradient = 0.0;
    } else {
      update = g > 0.0 ? -state->step(i) : (g < 0.0 ? state->step(i) : 0.0);
    }
    weights(i) += update;
    state->previous_update(i) = update;
    state->previous_gradient(i) = stored_gradient;
  }
  state->previous_error = error;
}

// Returns Adam's learning rate after `cycle` cycles:
// max(min rate, rate * decay^(cycle / decay_cycles)), exponent real-valued.
inline double AdamLearningRate(const TrainingOptions& options, int64_t cycle) {
  const double rate =
      options.adam_learning_rate *
      std::pow(options.adam_decay,
               static_cast<double>(cycle) / options.adam_decay_cycles);
  return std::max(rate, options.adam_min_learning_rate);
}

// One Adam update of *weights from a mean gradient.
inline void AdamUpdate(const TrainingOptions& options, double learning_rate,
                       const Eigen::Ref<const VectorXd>& gradient,
                       AdamState* state, Eigen::Ref<VectorXd> weights) {
  ++state->t;
  const double b1 = options.adam_beta1;
  const double b2 = options.adam_beta2;
  state->m = b1 * state->m + (1.0 - b1) * gradient;
  state->v = b2 * state->v + (1.0 - b2) * gradient.cwiseAbs2();
  const double c1 = 1.0 - std::pow(b1, static_cast<double>(state->t));
  const double c2 = 1.0 - std::pow(b2, static_cast<double>(state->t));
  weights.array() -= learning_rate * (state->m.array() / c1) /
                     ((state->v.array() / c2).sqrt() + options.adam_epsilon);
}

}  // namespace roboemu

#endif  // ROBOEMU_CORE_TRAINING_OPTIMIZER_H_

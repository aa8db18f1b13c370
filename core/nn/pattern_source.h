// The trainer's view of a problem: a source of scaled (input, target) pattern
// pairs. Emulator pattern sources (core/emulator/patterns.h) draw them from the
// analytical models; tests use synthetic functions.
#ifndef ROBOEMU_CORE_NN_PATTERN_SOURCE_H_
#define ROBOEMU_CORE_NN_PATTERN_SOURCE_H_

#include "core/base/eigen.h"
#include "core/base/random.h"

namespace roboemu {

// A set of patterns, one per column, inputs and targets both scaled to
// [-1, 1] (docs/model.md §6).
struct PatternSet {
  MatrixXd inputs;   // num_inputs x P
  MatrixXd targets;  // num_outputs x P

  int size() const { return static_cast<int>(inputs.cols()); }
};

// Draws random patterns. Implementations are immutable and thread-compatible:
// Draw() is const and uses only the caller's Rng.
class PatternSource {
 public:
  virtual ~PatternSource() = default;
  virtual int num_inputs() const = 0;
  virtual int num_outputs() const = 0;
  // Replaces *out with `count` freshly drawn patterns.
  virtual void Draw(int count, Rng& rng, PatternSet* out) const = 0;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_NN_PATTERN_SOURCE_H_

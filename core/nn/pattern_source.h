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
  // num_measured x P when the source has a readout (what the error measure
  // compares the readout with), else empty.
  MatrixXd measured;

  int size() const { return static_cast<int>(inputs.cols()); }
};

// For a source whose network predicts parts of what is measured (two
// readings combined into one, say): maps the network's outputs to the
// measured values that the error measure compares with
// PatternSet::measured. The network still learns its own targets.
// Immutable and thread-safe.
class OutputReadout {
 public:
  virtual ~OutputReadout() = default;
  virtual int num_measured() const = 0;
  // outputs: num_outputs x P; replaces *measured with num_measured x P.
  virtual void Read(const MatrixXd& outputs, MatrixXd* measured) const = 0;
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
  // Null when the network's outputs are measured against the targets
  // themselves; else owned by the source.
  virtual const OutputReadout* readout() const { return nullptr; }
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_NN_PATTERN_SOURCE_H_

// Small analytic pattern sources for the training tests (test-only,
// header-only): functions whose shape is known, so that what a test expects
// of the trainer does not depend on the robot world model.
#ifndef ROBOEMU_CORE_TRAINING_TEST_SOURCES_H_
#define ROBOEMU_CORE_TRAINING_TEST_SOURCES_H_

#include <cmath>
#include <functional>
#include <utility>

#include "core/base/random.h"
#include "core/nn/pattern_source.h"

namespace roboemu {

// Inputs uniform in [-1, 1]^2, targets `f(u, v)` written into the column.
template <int kOutputs>
class TwoInputSource : public PatternSource {
 public:
  using Target = std::function<void(double u, double v, double* out)>;
  explicit TwoInputSource(Target target) : target_(std::move(target)) {}
  int num_inputs() const override { return 2; }
  int num_outputs() const override { return kOutputs; }
  void Draw(int count, Rng& rng, PatternSet* out) const override {
    out->inputs.resize(2, count);
    out->targets.resize(kOutputs, count);
    for (int p = 0; p < count; ++p) {
      const double u = Uniform(rng, -1, 1);
      const double v = Uniform(rng, -1, 1);
      out->inputs.col(p) << u, v;
      target_(u, v, out->targets.col(p).data());
    }
  }

 private:
  Target target_;
};

// A smooth 2-D function with outputs well inside [-1, 1]:
// t0 = 0.6 sin(1.5 u) cos(v), t1 = 0.5 u v.
class SmoothSource : public TwoInputSource<2> {
 public:
  SmoothSource()
      : TwoInputSource([](double u, double v, double* t) {
          t[0] = 0.6 * std::sin(1.5 * u) * std::cos(v);
          t[1] = 0.5 * u * v;
        }) {}
};

// Targets from a known 2-3-1 tanh network: a 2-3-1 network can fit them
// exactly, so the error floor is 0.
class TeacherSource : public TwoInputSource<1> {
 public:
  TeacherSource()
      : TwoInputSource([](double u, double v, double* t) {
          t[0] = 0.5 * std::tanh(1.2 * u - 0.7 * v + 0.3) -
                 0.4 * std::tanh(-0.5 * u + 1.1 * v - 0.2) +
                 0.3 * std::tanh(0.8 * u + 0.9 * v) + 0.05;
        }) {}
};

// y = (u v, sin u).
class ProductSource : public TwoInputSource<2> {
 public:
  ProductSource()
      : TwoInputSource([](double u, double v, double* t) {
          t[0] = u * v;
          t[1] = std::sin(u);
        }) {}
};

// SmoothSource's patterns measured through a readout: the sum of the two
// outputs against the sum of the two targets.
class SummedSmoothSource : public SmoothSource {
 public:
  void Draw(int count, Rng& rng, PatternSet* out) const override {
    SmoothSource::Draw(count, rng, out);
    out->measured = out->targets.colwise().sum();
  }
  const OutputReadout* readout() const override { return &readout_; }

 private:
  class SumReadout : public OutputReadout {
   public:
    int num_measured() const override { return 1; }
    void Read(const MatrixXd& outputs, MatrixXd* measured) const override {
      *measured = outputs.colwise().sum();
    }
  };
  SumReadout readout_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_TRAINING_TEST_SOURCES_H_

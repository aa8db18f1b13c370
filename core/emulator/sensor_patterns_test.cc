#include "core/emulator/sensor_patterns.h"

#include <memory>

#include "core/base/random.h"
#include "core/emulator/patterns.h"
#include "core/emulator/trained_emulator.h"
#include "core/nn/network.h"
#include "core/training/metrics.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

EmulatorEncoding PerSensor(bool relative) {
  EmulatorEncoding e;
  e.form = EmulatorForm::kPerSensor;
  e.heading_cos_sin = true;
  e.relative_obstacles = relative;
  return e;
}

NetworkWeights RandomNetwork(int inputs, int hidden, int outputs,
                             uint64_t seed) {
  NetworkWeights n;
  n.num_inputs = inputs;
  n.hidden_units = hidden;
  n.num_outputs = outputs;
  n.weights.resize(NumNetworkParameters(inputs, hidden, outputs));
  Rng rng(seed);
  for (Eigen::Index i = 0; i < n.weights.size(); ++i) {
    n.weights[i] = Uniform(rng, -1.0, 1.0);
  }
  return n;
}

// Same Rng use as EmulatorPatternSource, the same targets, one column per
// sensor, and the features of FeatureEncoder.
TEST(EncodedPatternSourceTest, ExpandsTheVehicleDrawsPerSensor) {
  const EmulatorSpec spec = *StandardEmulatorSpec("en3");
  auto vehicle = EmulatorPatternSource::Create(spec);
  auto source = EncodedPatternSource::Create(spec, PerSensor(true));
  ASSERT_TRUE(vehicle.ok() && source.ok());
  EXPECT_EQ((*source)->num_inputs(), 8);
  EXPECT_EQ((*source)->num_outputs(), 1);
  Rng a(11), b(11);
  PatternSet plain, expanded;
  (*vehicle)->Draw(20, a, &plain);
  (*source)->Draw(20, b, &expanded);
  EXPECT_EQ(a(), b());  // the same number of draws
  ASSERT_EQ(expanded.size(), 20 * 34);
  ASSERT_EQ(expanded.targets.rows(), 1);
  for (int p = 0; p < 20; ++p) {
    for (int s = 0; s < 34; ++s) {
      ASSERT_EQ(expanded.targets(0, p * 34 + s), plain.targets(s, p))
          << "pattern " << p << " sensor " << s;
    }
  }
  Rng c(11);
  MatrixXd inputs, targets, features;
  (*vehicle)->DrawPhysical(20, c, &inputs, &targets);
  (*source)->encoder().Encode(inputs, &features);
  EXPECT_EQ(expanded.inputs, features);
}

TEST(EncodedPatternSourceTest, WholeVehicleFormKeepsTargets) {
  const EmulatorSpec spec = *StandardEmulatorSpec("en1");
  EmulatorEncoding e;
  e.heading_cos_sin = true;
  auto vehicle = EmulatorPatternSource::Create(spec);
  auto source = EncodedPatternSource::Create(spec, e);
  ASSERT_TRUE(vehicle.ok() && source.ok());
  Rng a(3), b(3);
  PatternSet plain, encoded;
  (*vehicle)->Draw(50, a, &plain);
  (*source)->Draw(50, b, &encoded);
  EXPECT_EQ(encoded.targets, plain.targets);
  ASSERT_EQ(encoded.inputs.rows(), 4);
  // x and y as before; theta as its cos and sin.
  EXPECT_EQ(encoded.inputs.topRows(2), plain.inputs.topRows(2));
  for (int p = 0; p < 50; ++p) {
    const double theta = kPi * plain.inputs(2, p);
    EXPECT_NEAR(encoded.inputs(2, p), std::cos(theta), 1e-12);
    EXPECT_NEAR(encoded.inputs(3, p), std::sin(theta), 1e-12);
  }
}

// The mean over the expanded columns of the squared error is the
// vehicle-level mean over patterns and outputs, so rms_pct measures the
// same thing in both forms.
TEST(EncodedPatternSourceTest, PerSensorRmsPctIsTheVehicleLevelMeasure) {
  const EmulatorSpec spec = *StandardEmulatorSpec("en3");
  const EmulatorEncoding encoding = PerSensor(true);
  auto source = EncodedPatternSource::Create(spec, encoding);
  ASSERT_TRUE(source.ok());
  const NetworkWeights net = RandomNetwork(8, 6, 1, 5);
  Rng rng(21);
  PatternSet set;
  (*source)->Draw(40, rng, &set);
  MatrixXd out;
  EvaluateNetwork(net, set.inputs, &out);
  const double per_column = RmsPct(set.targets, out);

  auto emulator = TrainedEmulator::Create(spec, encoding, net);
  ASSERT_TRUE(emulator.ok()) << emulator.status();
  Rng again(21);
  MatrixXd inputs, targets, outputs;
  (*source)->vehicle_source().DrawPhysical(40, again, &inputs, &targets);
  ASSERT_TRUE((*emulator)->Query(inputs.transpose(), &outputs, nullptr).ok());
  const LinearScaling& scaling = (*emulator)->output_scaling();
  const double vehicle_level =
      RmsPct(scaling.ToScaled(targets), scaling.ToScaled(outputs.transpose()));
  EXPECT_GT(per_column, 1.0);  // a random network is far off
  EXPECT_NEAR(per_column, vehicle_level, 1e-9 * vehicle_level);
}

}  // namespace
}  // namespace roboemu

#include "core/emulator/sensor_patterns.h"

#include <memory>

#include "core/base/random.h"
#include "core/emulator/patterns.h"
#include "core/emulator/trained_emulator.h"
#include "core/nn/network.h"
#include "core/training/metrics.h"
#include "core/world/sensors.h"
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

// The split form draws what the per-sensor form draws, with the two parts
// as targets and the reading as the measured value.
TEST(EncodedPatternSourceTest,
     SplitFormTargetsTheTwoPartsAndMeasuresTheReading) {
  const EmulatorSpec spec = *StandardEmulatorSpec("en4");
  EmulatorEncoding split_encoding = PerSensor(true);
  split_encoding.form = EmulatorForm::kPerSensorSplit;
  auto per_sensor = EncodedPatternSource::Create(spec, PerSensor(true));
  auto split = EncodedPatternSource::Create(spec, split_encoding);
  ASSERT_TRUE(per_sensor.ok() && split.ok());
  EXPECT_EQ((*per_sensor)->readout(), nullptr);
  const OutputReadout* readout = (*split)->readout();
  ASSERT_NE(readout, nullptr);
  EXPECT_EQ(readout->num_measured(), 1);
  EXPECT_EQ((*split)->num_outputs(), 2);
  EXPECT_EQ((*split)->num_inputs(), (*per_sensor)->num_inputs());

  const int count = 60;
  Rng a(5), b(5);
  PatternSet plain, parts;
  (*per_sensor)->Draw(count, a, &plain);
  (*split)->Draw(count, b, &parts);
  EXPECT_EQ(a(), b());
  EXPECT_EQ(parts.inputs, plain.inputs);
  EXPECT_EQ(parts.measured, plain.targets);
  ASSERT_EQ(parts.targets.rows(), 2);
  ASSERT_EQ(parts.targets.cols(), count * 34);

  // The parts: the readings of the main vehicle alone in the L, and of the
  // scene with no walls, scaled by 1 / R.
  Rng c(5);
  MatrixXd inputs, targets;
  (*split)->vehicle_source().DrawPhysical(count, c, &inputs, &targets);
  auto walls = SensorModel::Create(spec.vehicle, spec.environment);
  auto no_walls = SensorModel::Create(spec.vehicle, Environment{"empty", {}});
  ASSERT_TRUE(walls.ok() && no_walls.ok());
  MatrixXd wall_readings(34, count), vehicle_readings(34, count);
  walls->ComputeReadingsBatch(inputs.topRows(3), wall_readings);
  no_walls->ComputeReadingsBatch(inputs, vehicle_readings);
  const double r = spec.vehicle.sensor_range;
  int nearer_vehicle = 0;
  for (int p = 0; p < count; ++p) {
    for (int s = 0; s < 34; ++s) {
      const int column = p * 34 + s;
      ASSERT_NEAR(parts.targets(0, column), wall_readings(s, p) / r, 1e-15);
      ASSERT_NEAR(parts.targets(1, column), vehicle_readings(s, p) / r, 1e-15);
      nearer_vehicle += vehicle_readings(s, p) < wall_readings(s, p);
    }
  }
  EXPECT_GT(nearer_vehicle, 50);
  // The readout of perfect parts is the reading.
  MatrixXd read;
  readout->Read(parts.targets, &read);
  EXPECT_EQ(read, parts.measured);
}

}  // namespace
}  // namespace roboemu

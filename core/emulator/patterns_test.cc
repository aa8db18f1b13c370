#include "core/emulator/patterns.h"

#include <algorithm>
#include <cmath>

#include "core/emulator/test_extremes.h"
#include "core/world/dynamics.h"
#include "core/world/sensors.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

TEST(EmulatorPatternSourceTest, SensorPatternsInRangeAndScaled) {
  const EmulatorSpec spec = *StandardEmulatorSpec("en4");
  auto source = EmulatorPatternSource::Create(spec);
  ASSERT_TRUE(source.ok()) << source.status();
  EXPECT_EQ((*source)->num_inputs(), 6);
  EXPECT_EQ((*source)->num_outputs(), 34);
  Rng rng(11);
  MatrixXd in, out;
  (*source)->DrawPhysical(2000, rng, &in, &out);
  ASSERT_EQ(in.rows(), 6);
  ASSERT_EQ(in.cols(), 2000);
  ASSERT_EQ(out.rows(), 34);
  // en4: every coordinate in [0, 4.5), angles in [-pi, pi).
  for (int i : {0, 1, 3, 4}) {
    EXPECT_GE(MinOf(in.row(i)), 0.0);
    EXPECT_LT(MaxOf(in.row(i)), 4.5);
    EXPECT_LT(MinOf(in.row(i)), 0.05);  // the range is covered
    EXPECT_GT(MaxOf(in.row(i)), 4.45);
  }
  for (int i : {2, 5}) {
    EXPECT_GE(MinOf(in.row(i)), -kPi);
    EXPECT_LT(MaxOf(in.row(i)), kPi);
  }
  EXPECT_GE(MinOf(out), -3.0);
  EXPECT_LE(MaxOf(out), 3.0);
  // Targets are the model's readings.
  const SensorModel model =
      *SensorModel::Create(spec.vehicle, spec.environment);
  std::vector<double> r(34);
  for (int p = 0; p < 20; ++p) {
    model.ComputeReadings({in(0, p), in(1, p), in(2, p)},
                          {{in(3, p), in(4, p), in(5, p)}}, absl::MakeSpan(r));
    for (int i = 0; i < 34; ++i) ASSERT_EQ(out(i, p), r[i]);
  }
  // Draw() gives the same patterns scaled: (v - mid) / half.
  Rng rng2(11);
  PatternSet set;
  (*source)->Draw(2000, rng2, &set);
  EXPECT_EQ(set.size(), 2000);
  EXPECT_NEAR(set.inputs(0, 7), (in(0, 7) - 2.25) / 2.25, 1e-15);
  EXPECT_NEAR(set.targets(5, 9), out(5, 9) / 3.0, 1e-15);
  EXPECT_LE(MaxAbsOf(set.inputs), 1.0);
  EXPECT_LE(MaxAbsOf(set.targets), 1.0);
}

TEST(EmulatorPatternSourceTest, Dyn1DrawsTwoValuesAndZeroAngles) {
  const EmulatorSpec spec = *StandardEmulatorSpec("dyn1");
  auto source = EmulatorPatternSource::Create(spec);
  ASSERT_TRUE(source.ok());
  Rng rng(12);
  const int n = 40000;
  MatrixXd in, out;
  (*source)->DrawPhysical(n, rng, &in, &out);
  int zeros = 0, go = 0, left = 0;
  for (int p = 0; p < n; ++p) {
    ASSERT_TRUE(in(0, p) == 0 || in(0, p) == 1);
    ASSERT_TRUE(in(1, p) == -1 || in(1, p) == 1);
    ASSERT_GE(in(2, p), 0.0);
    ASSERT_LE(in(2, p), 0.6);
    zeros += in(2, p) == 0.0;
    go += in(0, p) == 1;
    left += in(1, p) == 1;
    const Movement m = ComputeMovement(
        spec.dynamics,
        {static_cast<int>(in(0, p)), static_cast<int>(in(1, p)), in(2, p)});
    ASSERT_EQ(out(0, p), m.forward);
    ASSERT_EQ(out(2, p), m.dtheta);
  }
  // Binomial standard deviations: 0.0015 and 0.0025.
  EXPECT_NEAR(zeros / double(n), 0.1, 0.01);
  EXPECT_NEAR(go / double(n), 0.5, 0.015);
  EXPECT_NEAR(left / double(n), 0.5, 0.015);
}

TEST(EmulatorPatternSourceTest, SameSeedSamePatterns) {
  auto source = *EmulatorPatternSource::Create(*StandardEmulatorSpec("en1"));
  Rng a(5), b(5);
  PatternSet x, y;
  source->Draw(100, a, &x);
  source->Draw(100, b, &y);
  EXPECT_EQ(x.inputs, y.inputs);
  EXPECT_EQ(x.targets, y.targets);
}

TEST(EmulatorPatternSourceTest, RejectsInvalidSpec) {
  EmulatorSpec spec = *StandardEmulatorSpec("en1");
  spec.x = {1, 0};
  EXPECT_FALSE(EmulatorPatternSource::Create(spec).ok());
}

}  // namespace
}  // namespace roboemu

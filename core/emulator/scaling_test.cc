#include "core/emulator/scaling.h"

#include <algorithm>
#include <cmath>

#include "core/base/random.h"
#include "core/emulator/test_extremes.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

TEST(LinearScalingTest, MapsRangeToUnitInterval) {
  VectorXd lo(2), hi(2);
  lo << 0, -3;
  hi << 6, 1;
  auto s = LinearScaling::Create(lo, hi);
  ASSERT_TRUE(s.ok());
  MatrixXd p(2, 3);
  p << 0, 3, 6,  //
      -3, -1, 1;
  const MatrixXd q = s->ToScaled(p);
  EXPECT_DOUBLE_EQ(q(0, 0), -1);
  EXPECT_DOUBLE_EQ(q(0, 1), 0);
  EXPECT_DOUBLE_EQ(q(0, 2), 1);
  EXPECT_DOUBLE_EQ(q(1, 0), -1);
  EXPECT_DOUBLE_EQ(q(1, 1), 0);
  EXPECT_DOUBLE_EQ(q(1, 2), 1);
  EXPECT_DOUBLE_EQ(s->PhysicalPerScaled()[0], 3);
  EXPECT_DOUBLE_EQ(s->PhysicalPerScaled()[1], 2);
}

TEST(LinearScalingTest, RoundTrip) {
  VectorXd lo(3), hi(3);
  lo << -kPi, 0.1, -100;
  hi << kPi, 0.2, 1e3;
  const LinearScaling s = *LinearScaling::Create(lo, hi);
  Rng rng(1);
  MatrixXd p(3, 50);
  for (int j = 0; j < 50; ++j) {
    for (int i = 0; i < 3; ++i) p(i, j) = Uniform(rng, lo[i] - 1, hi[i] + 1);
  }
  const MatrixXd back = s.ToPhysical(s.ToScaled(p));
  EXPECT_LT(MaxAbsOf(back - p), 1e-12);
}

TEST(LinearScalingTest, RejectsBadRanges) {
  VectorXd lo(1), hi(1), two(2);
  lo << 1;
  hi << 1;
  two << 0, 1;
  EXPECT_FALSE(LinearScaling::Create(lo, hi).ok());
  EXPECT_FALSE(LinearScaling::Create(lo, two).ok());
}

TEST(EmulatorScalingTest, InputsAndOutputsFromSpec) {
  const EmulatorSpec en3 = *StandardEmulatorSpec("en3");
  const LinearScaling in = InputScaling(en3);
  ASSERT_EQ(in.dims(), 6);
  EXPECT_EQ(in.lo()[4], 0.0);
  EXPECT_EQ(in.hi()[3], 6.0);
  const LinearScaling out = OutputScaling(en3);
  ASSERT_EQ(out.dims(), 34);
  EXPECT_EQ(out.lo()[7], -3.0);
  EXPECT_EQ(out.hi()[33], 3.0);
  const EmulatorSpec dyn1 = *StandardEmulatorSpec("dyn1");
  const LinearScaling din = InputScaling(dyn1);
  EXPECT_EQ(din.lo()[1], -1.0);
  EXPECT_EQ(din.hi()[2], 0.6);
  const LinearScaling dout = OutputScaling(dyn1);
  EXPECT_NEAR(dout.hi()[0], 0.25, 1e-15);
  EXPECT_NEAR(dout.hi()[1], 0.15715233, 5e-9);
  EXPECT_NEAR(dout.lo()[2], -0.04898859, 5e-9);
}

}  // namespace
}  // namespace roboemu

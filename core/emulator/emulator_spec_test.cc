#include "core/emulator/emulator_spec.h"

#include <cmath>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(EmulatorSpecTest, StandardSpecsFollowSpecSection6) {
  for (const std::string& name : StandardEmulatorNames()) {
    auto spec = StandardEmulatorSpec(name);
    ASSERT_TRUE(spec.ok()) << name;
    EXPECT_EQ(spec->name, name);
    EXPECT_TRUE(ValidateEmulatorSpec(*spec).ok()) << name;
  }
  const EmulatorSpec en1 = *StandardEmulatorSpec("en1");
  EXPECT_EQ(en1.environment.walls.size(), 1u);
  EXPECT_EQ(en1.x.lo, 0.0);
  EXPECT_EQ(en1.x.hi, 6.0);
  EXPECT_EQ(en1.y.lo, 0.0);  // WT - 0.5
  EXPECT_EQ(en1.y.hi, 4.5);  // WT + 4
  EXPECT_EQ(en1.theta.lo, -kPi);
  EXPECT_EQ(NumInputs(en1), 3);
  EXPECT_EQ(NumOutputs(en1), 34);
  const EmulatorSpec en2 = *StandardEmulatorSpec("en2");
  EXPECT_EQ(en2.environment.walls.size(), 2u);
  EXPECT_EQ(en2.x.lo, 0.0);
  EXPECT_EQ(en2.x.hi, 4.5);
  const EmulatorSpec en4 = *StandardEmulatorSpec("en4");
  EXPECT_EQ(en4.num_obstacles, 1);
  EXPECT_EQ(en4.obstacle_x.hi, 4.5);
  EXPECT_EQ(NumInputs(en4), 6);
  EXPECT_THAT(InputNames(en4),
              ElementsAre("x", "y", "theta", "ox1", "oy1", "otheta1"));
  const EmulatorSpec wide = *StandardEmulatorSpec("en1_wide");
  EXPECT_EQ(wide.y.lo, -1.5);
  EXPECT_EQ(wide.y.hi, 8.5);
  const EmulatorSpec dyn1 = *StandardEmulatorSpec("dyn1");
  EXPECT_EQ(dyn1.kind, EmulatorKind::kDynamics);
  EXPECT_EQ(dyn1.zero_angle_probability, 0.1);
  EXPECT_THAT(InputNames(dyn1), ElementsAre("go", "turn", "angle"));
  EXPECT_THAT(OutputNames(dyn1), ElementsAre("forward", "left", "dtheta"));
  const std::vector<std::string> out = OutputNames(en1);
  ASSERT_EQ(out.size(), 34u);
  EXPECT_EQ(out[0], "r0");
  EXPECT_EQ(out[33], "r33");
  EXPECT_EQ(StandardEmulatorSpec("en9").status().code(),
            absl::StatusCode::kNotFound);
}

TEST(EmulatorSpecTest, ValidationNamesField) {
  EmulatorSpec s = *StandardEmulatorSpec("en3");
  s.num_obstacles = -1;
  EXPECT_THAT(std::string(ValidateEmulatorSpec(s).message()),
              HasSubstr("emulator.num_obstacles"));
  s = *StandardEmulatorSpec("en3");
  s.obstacle_y = {2, 1};
  EXPECT_THAT(std::string(ValidateEmulatorSpec(s).message()),
              HasSubstr("emulator.obstacle_y"));
  s = *StandardEmulatorSpec("en1");
  s.vehicle.width = -1;
  EXPECT_EQ(ValidateEmulatorSpec(s).message(),
            "vehicle.width: must be > 0, got -1");
  s = *StandardEmulatorSpec("dyn1");
  s.zero_angle_probability = 1.5;
  EXPECT_THAT(std::string(ValidateEmulatorSpec(s).message()),
              HasSubstr("emulator.zero_angle_probability"));
  s = *StandardEmulatorSpec("en1");
  s.name = "";
  EXPECT_FALSE(ValidateEmulatorSpec(s).ok());
}

}  // namespace
}  // namespace roboemu

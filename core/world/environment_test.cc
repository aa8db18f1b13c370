#include "core/world/environment.h"

#include <cmath>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

TEST(EnvironmentTest, NamedAndValidated) {
  auto l = NamedEnvironment("l_shape", 0.5);
  ASSERT_TRUE(l.ok());
  EXPECT_EQ(l->walls.size(), 2u);
  EXPECT_FALSE(NamedEnvironment("maze", 0.5).ok());
  Environment bad{"bad", {{{1.0, 1.0}, 0.0}}};
  EXPECT_THAT(std::string(ValidateEnvironment(bad).message()),
              testing::HasSubstr("environment.walls[0].normal"));
  EXPECT_TRUE(ValidateEnvironment(Environment{"empty", {}}).ok());
}

TEST(EnvironmentTest, TransformMovesFaces) {
  // Rotating the straight wall by pi/2 about the origin: the wall fills
  // x > -WT, i.e. normal (-1, 0), offset WT; then shifting by (2, 0).
  const Environment e =
      TransformEnvironment(StraightWall(0.5), kPi / 2, {2, 0});
  ASSERT_EQ(e.walls.size(), 1u);
  EXPECT_NEAR(e.walls[0].normal.x, -1.0, 1e-15);
  EXPECT_NEAR(e.walls[0].normal.y, 0.0, 1e-15);
  EXPECT_NEAR(e.walls[0].offset, 0.5 - 2.0, 1e-15);
}

}  // namespace
}  // namespace roboemu

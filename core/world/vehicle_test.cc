#include "core/world/vehicle.h"

#include <cmath>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

TEST(VehicleTest, LayoutFollowsSpecTable) {
  const std::vector<Sensor> s = SensorLayout(VehicleGeometry());
  ASSERT_EQ(s.size(), 34u);
  const double sep = 2.5 / 12;
  EXPECT_EQ(s[0].face, Face::kRight);
  EXPECT_NEAR(s[0].position.x, -2.0 + 0.5 * sep, 1e-15);
  EXPECT_DOUBLE_EQ(s[0].position.y, -0.5);
  EXPECT_DOUBLE_EQ(s[0].direction.y, -1.0);
  EXPECT_NEAR(s[11].position.x, 0.5 - 0.5 * sep, 1e-15);
  EXPECT_EQ(s[12].face, Face::kLeft);
  EXPECT_EQ(s[12].index_on_face, 0);
  EXPECT_NEAR(s[12].position.x, s[0].position.x, 1e-15);
  EXPECT_DOUBLE_EQ(s[12].position.y, 0.5);
  EXPECT_EQ(s[24].face, Face::kFront);
  EXPECT_DOUBLE_EQ(s[24].position.x, 0.5);
  EXPECT_NEAR(s[24].position.y, -0.4, 1e-15);
  EXPECT_DOUBLE_EQ(s[24].direction.x, 1.0);
  EXPECT_EQ(s[29].face, Face::kRear);
  EXPECT_DOUBLE_EQ(s[29].position.x, -2.0);
  EXPECT_NEAR(s[33].position.y, 0.4, 1e-15);
  EXPECT_DOUBLE_EQ(s[33].direction.x, -1.0);
}

TEST(VehicleTest, ValidationNamesField) {
  VehicleGeometry g;
  g.width = -1;
  EXPECT_EQ(ValidateVehicleGeometry(g).message(),
            "vehicle.width: must be > 0, got -1");
  g = VehicleGeometry();
  g.front_sensors = -2;
  EXPECT_THAT(std::string(ValidateVehicleGeometry(g).message()),
              testing::HasSubstr("vehicle.front_sensors"));
  EXPECT_TRUE(ValidateVehicleGeometry(VehicleGeometry()).ok());
}

TEST(VehicleTest, CornersAtPose) {
  Vec2 c[4];
  VehicleCorners(VehicleGeometry(), {1, 1, kPi / 2}, c);
  // Heading +y: the rear-right corner is 2 behind and 0.5 to the right.
  EXPECT_NEAR(c[0].x, 1.5, 1e-15);
  EXPECT_NEAR(c[0].y, -1.0, 1e-15);
  EXPECT_NEAR(c[2].x, 0.5, 1e-15);
  EXPECT_NEAR(c[2].y, 1.5, 1e-15);
}

TEST(VehicleTest, CustomCounts) {
  VehicleGeometry g;
  g.right_sensors = 4;
  g.front_sensors = 1;
  g.left_sensors = 0;
  g.rear_sensors = 0;
  const std::vector<Sensor> s = SensorLayout(g);
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(NumSensors(g), 5);
  EXPECT_NEAR(s[1].position.x, -2.0 + 1.5 * 2.5 / 4, 1e-15);
  EXPECT_EQ(s[4].face, Face::kFront);
  EXPECT_NEAR(s[4].position.y, 0.0, 1e-15);
}

}  // namespace
}  // namespace roboemu

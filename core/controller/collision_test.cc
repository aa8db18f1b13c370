#include "core/controller/collision.h"

#include <vector>

#include "core/base/geometry.h"
#include "core/world/environment.h"
#include "core/world/vehicle.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

// docs/model.md §2 defaults: the body is u in [-2, 0.5], v in [-0.5, 0.5].
const VehicleGeometry kGeometry;
constexpr double kWt = 0.5;

TEST(BodyHitsWallTest, CornerExactlyOnTheFaceIsNoCollision) {
  const Wall wall = StraightWall(kWt).walls[0];  // fills y < 0.5
  // Heading 0 at y = 1: the right corners sit at y = 0.5 exactly.
  EXPECT_FALSE(BodyHitsWall(kGeometry, {0.0, 1.0, 0.0}, wall));
  EXPECT_TRUE(BodyHitsWall(kGeometry, {0.0, 1.0 - 1e-9, 0.0}, wall));
  EXPECT_FALSE(BodyHitsWall(kGeometry, {3.0, 2.0, 0.0}, wall));
}

TEST(BodyHitsWallTest, RotatedBodyHitsWithOneCorner) {
  const Wall wall = StraightWall(kWt).walls[0];
  // Heading pi/2: the body spans y in [y - 2, y + 0.5]; its rear corners are
  // at y - 2.
  EXPECT_FALSE(BodyHitsWall(kGeometry, {0.0, 2.6, kPi / 2}, wall));
  EXPECT_TRUE(BodyHitsWall(kGeometry, {0.0, 2.4, kPi / 2}, wall));
  // The second wall of the L fills x < 0.5.
  const Wall side = LShapedWall(kWt).walls[1];
  EXPECT_FALSE(BodyHitsWall(kGeometry, {2.5, 3.0, 0.0}, side));
  EXPECT_TRUE(BodyHitsWall(kGeometry, {2.5 - 1e-9, 3.0, 0.0}, side));
}

TEST(BodiesOverlapTest, TouchingAlongAnEdgeOrAtACornerIsNoCollision) {
  const Pose a{0.0, 0.0, 0.0};  // x in [-2, 0.5], y in [-0.5, 0.5]
  // Side by side, sharing the edge y = 0.5 over x in [-1.7, 0.5].
  EXPECT_FALSE(BodiesOverlap(kGeometry, a, {0.3, 1.0, 0.0}));
  // Nose to tail, sharing the edge x = 0.5.
  EXPECT_FALSE(BodiesOverlap(kGeometry, a, {2.5, 0.0, 0.0}));
  // Only the corner (0.5, 0.5) in common.
  EXPECT_FALSE(BodiesOverlap(kGeometry, a, {2.5, 1.0, 0.0}));
  // Head-on (b faces -x), front bumpers touching at x = 0.5.
  EXPECT_FALSE(BodiesOverlap(kGeometry, a, {1.0, 0.0, kPi}));
}

TEST(BodiesOverlapTest, OverlappingBodiesCollide) {
  const Pose a{0.0, 0.0, 0.0};
  EXPECT_TRUE(BodiesOverlap(kGeometry, a, {0.3, 1.0 - 1e-9, 0.0}));
  EXPECT_TRUE(BodiesOverlap(kGeometry, a, {2.5 - 1e-9, 0.0, 0.0}));
  EXPECT_TRUE(BodiesOverlap(kGeometry, a, {2.5 - 1e-9, 1.0 - 1e-9, 0.0}));
  EXPECT_TRUE(BodiesOverlap(kGeometry, a, a));
  // Crossing at right angles: b spans x in [-1.5, -0.5], y in [-1.5, 1].
  EXPECT_TRUE(BodiesOverlap(kGeometry, a, {-1.0, 0.5, kPi / 2}));
  // The overlap is symmetric.
  EXPECT_TRUE(BodiesOverlap(kGeometry, {-1.0, 0.5, kPi / 2}, a));
}

TEST(BodiesOverlapTest, RotatedBodiesSeparatedOnlyAlongTheirOwnAxes) {
  // b is turned by 45 degrees about its axle at (1.6, 1.6). Its rectangle
  // reaches below y = 0.5 and left of x = 0.5 (a's extent), so a's axes do
  // not separate them; its own forward axis does: along (1, 1)/sqrt(2),
  // a's corners project to at most (0.5 + 0.5)/sqrt(2) = 0.707 and b's
  // rear bumper sits at 1.6 sqrt(2) - 2 = 0.263. Hence they overlap.
  const Pose a{0.0, 0.0, 0.0};
  EXPECT_TRUE(BodiesOverlap(kGeometry, a, {1.6, 1.6, kPi / 4}));
  // Moved out along the diagonal to (2.1, 2.1): the rear bumper projects to
  // 2.1 sqrt(2) - 2 = 0.970 > 0.707, a separating axis.
  EXPECT_FALSE(BodiesOverlap(kGeometry, a, {2.1, 2.1, kPi / 4}));
}

TEST(VehicleCollidesTest, ChecksWallsAndEveryOtherVehicle) {
  const Environment env = StraightWall(kWt);
  const std::vector<Pose> poses = {
      {0.0, 2.0, 0.0}, {0.0, 3.0 - 1e-9, kPi}, {10.0, 0.9, 0.0}};
  // Vehicle 1 (y in [2.5, 3.5] minus 1e-9) overlaps vehicle 0's top edge.
  EXPECT_TRUE(VehicleCollides(kGeometry, env, poses, 0));
  EXPECT_TRUE(VehicleCollides(kGeometry, env, poses, 1));
  // Vehicle 2's right side is at y = 0.4, inside the wall.
  EXPECT_TRUE(VehicleCollides(kGeometry, env, poses, 2));
  const std::vector<Pose> apart = {{0.0, 2.0, 0.0}, {0.0, 3.0, kPi}};
  EXPECT_FALSE(VehicleCollides(kGeometry, env, apart, 0));
  EXPECT_FALSE(VehicleCollides(kGeometry, env, apart, 1));
}

}  // namespace
}  // namespace roboemu

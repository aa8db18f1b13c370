#include "core/controller/collision.h"

#include <cmath>
#include <utility>
#include <vector>

#include "core/base/geometry.h"
#include "core/base/random.h"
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

double& Coordinate(Pose& pose, int k) {
  return k == 0 ? pose.x : k == 1 ? pose.y : pose.theta;
}

// The body of a at the origin, heading 0, spans x in [-2, 0.5] and y in
// [-0.5, 0.5].
TEST(BodyClearanceTest, DistanceBetweenBodiesApart) {
  const Pose a{0.0, 0.0, 0.0};
  // Side by side: b spans y in [0.8, 1.8].
  EXPECT_NEAR(BodyClearance(kGeometry, a, {0.3, 1.3, 0.0}), 0.3, 1e-15);
  // Nose to tail: b's rear bumper at x = 1.
  EXPECT_NEAR(BodyClearance(kGeometry, a, {3.0, 0.0, 0.0}), 0.5, 1e-15);
  // Head-on: b faces -x, its front bumper at x = 1.5.
  EXPECT_NEAR(BodyClearance(kGeometry, a, {2.0, 0.0, kPi}), 1.0, 1e-15);
  // Corner to corner: a's (0.5, 0.5) and b's rear-right (1.5, 0.9), farther
  // than the separating axes' gap of 1.
  EXPECT_NEAR(BodyClearance(kGeometry, a, {3.5, 1.4, 0.0}), std::sqrt(1.16),
              1e-15);
  // b turned by 45 degrees with its rear-right corner, R(pi/4) (-2, -0.5) =
  // (-1.5, -2.5) / sqrt(2) from its axle, at (0, 1.2), above a's top edge.
  const double r = std::sqrt(2.0);
  EXPECT_NEAR(BodyClearance(kGeometry, a, {1.5 / r, 1.2 + 2.5 / r, kPi / 4}),
              0.7, 1e-14);
}

TEST(BodyClearanceTest, ZeroWhenTouchingNegativeWhenOverlapping) {
  const Pose a{0.0, 0.0, 0.0};
  EXPECT_EQ(BodyClearance(kGeometry, a, {0.3, 1.0, 0.0}), 0.0);
  // Rotating by pi rounds (sin(pi) is 1.2e-16).
  EXPECT_NEAR(BodyClearance(kGeometry, a, {1.0, 0.0, kPi}), 0.0, 1e-15);
  EXPECT_EQ(BodyClearance(kGeometry, a, {2.5, 1.0, 0.0}), 0.0);
  // b 0.2 into a's top edge: moving it 0.2 up is the shortest way out.
  EXPECT_NEAR(BodyClearance(kGeometry, a, {0.3, 0.8, 0.0}), -0.2, 1e-15);
  // Nose 0.3 into the other's nose.
  EXPECT_NEAR(BodyClearance(kGeometry, a, {0.7, 0.0, kPi}), -0.3, 1e-15);
  // The same pose: out sideways by the width.
  EXPECT_EQ(BodyClearance(kGeometry, a, a), -1.0);
  // The 45-degree body with its corner at (0, 0.3), 0.2 deep.
  const double r = std::sqrt(2.0);
  EXPECT_NEAR(BodyClearance(kGeometry, a, {1.5 / r, 0.3 + 2.5 / r, kPi / 4}),
              -0.2, 1e-14);
}

TEST(BodyClearanceTest, SymmetricAndConsistentWithTheOverlapTest) {
  Rng rng(5);
  for (int i = 0; i < 200; ++i) {
    const Pose a{Uniform(rng, -3.0, 3.0), Uniform(rng, -3.0, 3.0),
                 Uniform(rng, -kPi, kPi)};
    const Pose b{Uniform(rng, -3.0, 3.0), Uniform(rng, -3.0, 3.0),
                 Uniform(rng, -kPi, kPi)};
    const double c = BodyClearance(kGeometry, a, b);
    EXPECT_NEAR(BodyClearance(kGeometry, b, a), c, 1e-14);
    EXPECT_EQ(c < 0.0, BodiesOverlap(kGeometry, a, b)) << i;
  }
}

TEST(BodyClearanceTest, GradientByHandBetweenCorners) {
  // The corners (0.5, 0.5) of a and (1.5, 0.9) of b are closest: the
  // distance grows along g = (1, 0.4) / sqrt(1.16) when b moves; turning a
  // moves its corner along (-0.5, 0.5), turning b its corner (-2, -0.5) from
  // its axle along (0.5, -2).
  double d_a[3], d_b[3];
  BodyClearance(kGeometry, {0.0, 0.0, 0.0}, {3.5, 1.4, 0.0}, d_a, d_b);
  const double n = std::sqrt(1.16);
  EXPECT_NEAR(d_b[0], 1.0 / n, 1e-15);
  EXPECT_NEAR(d_b[1], 0.4 / n, 1e-15);
  EXPECT_NEAR(d_b[2], -0.3 / n, 1e-15);
  EXPECT_NEAR(d_a[0], -1.0 / n, 1e-15);
  EXPECT_NEAR(d_a[1], -0.4 / n, 1e-15);
  EXPECT_NEAR(d_a[2], 0.3 / n, 1e-15);
}

TEST(BodyClearanceTest, GradientMatchesCentralDifferences) {
  const double r = std::sqrt(2.0);
  std::vector<std::pair<Pose, Pose>> pairs = {
      {{0.0, 0.0, 0.0}, {3.5, 1.4, 0.1}},
      {{0.0, 0.0, 0.2}, {1.5 / r, 1.2 + 2.5 / r, kPi / 4}},
      {{0.0, 0.0, -0.1}, {1.5 / r, 0.3 + 2.5 / r, kPi / 4}},
      {{0.0, 0.0, 0.05}, {0.7, 0.1, kPi - 0.1}},
      {{0.0, 2.0, 0.3}, {3.0, 3.1, kPi + 0.2}}};
  Rng rng(7);
  for (int i = 0; i < 20; ++i) {
    pairs.push_back({{Uniform(rng, -3.0, 3.0), Uniform(rng, -3.0, 3.0),
                      Uniform(rng, -kPi, kPi)},
                     {Uniform(rng, -3.0, 3.0), Uniform(rng, -3.0, 3.0),
                      Uniform(rng, -kPi, kPi)}});
  }
  const double h = 1e-6;
  for (const auto& [a, b] : pairs) {
    double d[2][3];
    BodyClearance(kGeometry, a, b, d[0], d[1]);
    for (int body = 0; body < 2; ++body) {
      for (int k = 0; k < 3; ++k) {
        Pose moved[2][2] = {{a, b}, {a, b}};
        Coordinate(moved[0][body], k) += h;
        Coordinate(moved[1][body], k) -= h;
        const double fd = (BodyClearance(kGeometry, moved[0][0], moved[0][1]) -
                           BodyClearance(kGeometry, moved[1][0], moved[1][1])) /
                          (2 * h);
        EXPECT_NEAR(d[body][k], fd, 1e-8)
            << "body " << body << " coordinate " << k << " at b = (" << b.x
            << ", " << b.y << ", " << b.theta << ")";
      }
    }
  }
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

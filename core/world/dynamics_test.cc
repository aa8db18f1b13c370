#include "core/world/dynamics.h"

#include <cmath>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

constexpr double kS = 0.25;  // docs/model.md §5 default dist_per_interval
constexpr double kW = 1.0;

DynamicsOptions Seed() { return DynamicsOptions(); }
DynamicsOptions Ackermann() {
  DynamicsOptions o;
  o.steering = SteeringModel::kAckermann;
  return o;
}

// Crossing of the lines p1 + t d1 and p2 + u d2.
Vec2 Intersect(Vec2 p1, Vec2 d1, Vec2 p2, Vec2 d2) {
  const double t = Cross(p2 - p1, d2) / Cross(d1, d2);
  return p1 + t * d1;
}

// Frame (x right, y forward). A front wheel at (x0, 0) steered right by
// `delta` heads (sin delta, cos delta); its perpendicular is
// (cos delta, -sin delta).
Vec2 WheelPerp(double delta) { return {std::cos(delta), -std::sin(delta)}; }

// Right-turn movement from rotating the front-axle centre about `cor`
// clockwise by the angle giving arc length s.
// Long double: for a small angle the radius is large and the cosine form
// cancels.
Movement RigidRightTurn(Vec2 cor) {
  const long double cx = cor.x, cy = cor.y;
  const long double r = std::sqrt(cx * cx + cy * cy);
  const long double phi = kS / r;
  // Clockwise rotation by phi in a right-handed (x right, y forward) frame.
  const long double px = cx + std::cos(phi) * -cx + std::sin(phi) * -cy;
  const long double py = cy - std::sin(phi) * -cx + std::cos(phi) * -cy;
  return {static_cast<double>(py), static_cast<double>(-px),
          static_cast<double>(-phi)};
}

void ExpectMovementNear(const Movement& a, const Movement& b, double tol) {
  EXPECT_NEAR(a.forward, b.forward, tol);
  EXPECT_NEAR(a.left, b.left, tol);
  EXPECT_NEAR(a.dtheta, b.dtheta, tol);
}

TEST(DynamicsTest, SeedIsRigidRotationAboutWheelPerpendiculars) {
  for (double a : {1e-6, 0.01, 0.1, 0.3, 0.45, 0.6}) {
    SCOPED_TRACE(a);
    const double b = 1.2 * a;
    // Outside (left) wheel at -W/2 steered by A, inside at +W/2 by SF*A.
    const Vec2 cor =
        Intersect({-kW / 2, 0}, WheelPerp(a), {kW / 2, 0}, WheelPerp(b));
    ExpectMovementNear(ComputeMovement(Seed(), {1, -1, a}), RigidRightTurn(cor),
                       1e-12);
  }
}

TEST(DynamicsTest, AckermannIsRigidRotationAboutRearAxlePoint) {
  const double l = 1.5;
  for (double a : {1e-6, 0.01, 0.1, 0.3, 0.45, 0.6}) {
    SCOPED_TRACE(a);
    // The outside wheel's perpendicular meets the rear-axle line y = -L.
    const Vec2 cor = Intersect({-kW / 2, 0}, WheelPerp(a), {0, -l}, {1, 0});
    ExpectMovementNear(ComputeMovement(Ackermann(), {1, -1, a}),
                       RigidRightTurn(cor), 1e-12);
  }
}

TEST(DynamicsTest, LeftIsMirrorOfRight) {
  for (const DynamicsOptions& o : {Seed(), Ackermann()}) {
    for (double a : {0.0, 1e-9, 0.05, 0.33, 0.6}) {
      const Movement r = ComputeMovement(o, {1, -1, a});
      const Movement l = ComputeMovement(o, {1, 1, a});
      EXPECT_EQ(l.forward, r.forward);
      EXPECT_EQ(l.left, -r.left);
      EXPECT_EQ(l.dtheta, -r.dtheta);
      if (a > 0) {
        EXPECT_GT(l.left, 0.0);
        EXPECT_GT(l.dtheta, 0.0);
      }
    }
  }
}

TEST(DynamicsTest, StopAndStraightThreshold) {
  for (const DynamicsOptions& o : {Seed(), Ackermann()}) {
    for (int turn : {-1, 1}) {
      const Movement stop = ComputeMovement(o, {0, turn, 0.4});
      EXPECT_EQ(stop.forward, 0.0);
      EXPECT_EQ(stop.left, 0.0);
      EXPECT_EQ(stop.dtheta, 0.0);
      const Movement straight = ComputeMovement(o, {1, turn, 0.999e-9});
      EXPECT_EQ(straight.forward, kS);
      EXPECT_EQ(straight.left, 0.0);
      EXPECT_EQ(straight.dtheta, 0.0);
      EXPECT_NE(ComputeMovement(o, {1, turn, 1e-9}).dtheta, 0.0);
    }
  }
  // The seed model jumps at the threshold: radius ~5.5 just above it.
  EXPECT_NEAR(ComputeMovement(Seed(), {1, 1, 1e-9}).dtheta, kS / 5.5, 1e-9);
}

TEST(DynamicsTest, AckermannContinuousAtZero) {
  for (double a : {1e-4, 1e-6, 1e-8}) {
    const Movement m = ComputeMovement(Ackermann(), {1, 1, a});
    // phi ~ s tan(A) / L.
    EXPECT_NEAR(m.dtheta, kS * a / 1.5, 1e-2 * kS * a / 1.5 + 1e-15);
    EXPECT_NEAR(m.forward, kS, 10 * a);
    EXPECT_NEAR(m.left, 0.0, 10 * a);
  }
}

TEST(DynamicsTest, SeedRadiusTendsToFiveAndAHalf) {
  // docs/model.md §5: the centre tends to (W/2 (SF+1)/(SF-1), 0) = (5.5, 0).
  EXPECT_NEAR(ComputeMovement(Seed(), {1, -1, 1e-7}).dtheta, -kS / 5.5, 1e-9);
  for (int i = 0; i <= 600; ++i) {
    const double a = std::max(1e-9, 0.6 * i / 600);
    const double d = std::abs(ComputeMovement(Seed(), {1, 1, a}).dtheta);
    EXPECT_GE(d, 0.045454);
    EXPECT_LE(d, 0.048989);
  }
}

// A long-double evaluation from the wheel-perpendicular construction.
TEST(DynamicsTest, PrecisionAtTinyAngle) {
  const long double a = 1e-8L, b = 1.2L * a, w = 1.0L, s = 0.25L;
  const long double ta = std::tan(a), tb = std::tan(b);
  const long double x = w / 2 * (tb + ta) / (tb - ta);
  const long double y = -ta * w * tb / (tb - ta);
  const long double r = std::sqrt(x * x + y * y);
  const long double phi = s / r;
  const long double d = 2 * r * std::sin(phi / 2);
  const long double alpha = std::atan2(-y, x);
  const long double forward = d * std::cos(phi / 2 + alpha);
  const long double right = d * std::sin(phi / 2 + alpha);
  const Movement m = ComputeMovement(Seed(), {1, -1, 1e-8});
  EXPECT_NEAR(m.forward, static_cast<double>(forward), 1e-14);
  EXPECT_NEAR(m.left, static_cast<double>(-right), 1e-14 * std::abs(right));
  EXPECT_NEAR(m.dtheta, static_cast<double>(-phi), 1e-14 * phi);
}

TEST(DynamicsTest, StepPoseAndRollout) {
  const Pose p = StepPose({1, 2, kPi / 2}, {1, 0.5, 0.1});
  EXPECT_NEAR(p.x, 0.5, 1e-15);
  EXPECT_NEAR(p.y, 3.0, 1e-15);
  EXPECT_NEAR(p.theta, kPi / 2 + 0.1, 1e-15);
  EXPECT_NEAR(StepPose({0, 0, 3.1}, {0, 0, 0.1}).theta, 3.2 - 2 * kPi, 1e-12);

  std::vector<Control> straight(4, Control{1, 1, 0.0});
  const std::vector<Pose> line = Rollout(Seed(), {0, 0, 0}, straight);
  ASSERT_EQ(line.size(), 5u);
  EXPECT_NEAR(line[4].x, 1.0, 1e-15);
  EXPECT_EQ(line[4].y, 0.0);

  // A constant turn keeps the front axle on a circle about the centre of
  // rotation (ackermann: (L/tan A - W/2) to the right, L behind).
  const double a = 0.3;
  std::vector<Control> turn(100, Control{1, -1, a});
  const std::vector<Pose> arc = Rollout(Ackermann(), {0, 0, 0}, turn);
  // Start heading +x: "right" is -y, "behind" is -x.
  const Vec2 cor{-1.5, -(1.5 / std::tan(a) - 0.5)};
  const double r = std::hypot(cor.x, cor.y);
  for (const Pose& q : arc) {
    EXPECT_NEAR(std::hypot(q.x - cor.x, q.y - cor.y), r, 1e-9);
  }
  EXPECT_NEAR(arc[100].theta, WrapAngle(-100 * kS / r), 1e-9);
}

TEST(DynamicsTest, DefaultBoundsMatchSpecFigures) {
  const MovementBounds b = ComputeMovementBounds(Seed());
  EXPECT_NEAR(b.lo.forward, 0.0, 1e-15);
  EXPECT_NEAR(b.hi.forward, 0.25, 1e-15);
  EXPECT_NEAR(b.hi.left, 0.15715233, 5e-9);
  EXPECT_NEAR(b.lo.left, -0.15715233, 5e-9);
  EXPECT_NEAR(b.hi.dtheta, 0.04898859, 5e-9);
  EXPECT_NEAR(b.lo.dtheta, -0.04898859, 5e-9);
}

TEST(DynamicsTest, BoundsContainAndReachSamples) {
  for (const DynamicsOptions& o : {Seed(), Ackermann()}) {
    const MovementBounds b = ComputeMovementBounds(o);
    double max_left = 0, max_dtheta = 0;
    for (int i = 0; i <= 20000; ++i) {
      const double a = o.max_steer * i / 20000;
      for (int turn : {-1, 1}) {
        const Movement m = ComputeMovement(o, {1, turn, a});
        EXPECT_GE(m.forward, b.lo.forward);
        EXPECT_LE(m.forward, b.hi.forward);
        EXPECT_GE(m.left, b.lo.left);
        EXPECT_LE(m.left, b.hi.left);
        EXPECT_GE(m.dtheta, b.lo.dtheta);
        EXPECT_LE(m.dtheta, b.hi.dtheta);
        max_left = std::max(max_left, m.left);
        max_dtheta = std::max(max_dtheta, m.dtheta);
      }
    }
    EXPECT_NEAR(b.hi.left, max_left, 1e-6);
    EXPECT_NEAR(b.hi.dtheta, max_dtheta, 1e-6);
  }
}

TEST(DynamicsTest, Validation) {
  EXPECT_TRUE(ValidateDynamicsOptions(Seed()).ok());
  EXPECT_TRUE(ValidateDynamicsOptions(Ackermann()).ok());
  DynamicsOptions o;
  o.steer_scale = 1.0;
  EXPECT_THAT(std::string(ValidateDynamicsOptions(o).message()),
              testing::HasSubstr("dynamics.steer_scale"));
  o = Seed();
  o.max_steer = 1.4;  // 1.2 * 1.4 > pi/2
  EXPECT_THAT(std::string(ValidateDynamicsOptions(o).message()),
              testing::HasSubstr("dynamics.max_steer"));
  o = Ackermann();
  o.max_steer = 1.0;  // atan(1.5) = 0.983
  EXPECT_FALSE(ValidateDynamicsOptions(o).ok());
  EXPECT_FALSE(ValidateControl(Seed(), {2, 1, 0}).ok());
  EXPECT_FALSE(ValidateControl(Seed(), {1, 0, 0}).ok());
  EXPECT_FALSE(ValidateControl(Seed(), {1, 1, 0.7}).ok());
  EXPECT_FALSE(ValidateControl(Seed(), {1, 1, -0.1}).ok());
  EXPECT_TRUE(ValidateControl(Seed(), {0, -1, 0.6}).ok());
}

}  // namespace
}  // namespace roboemu

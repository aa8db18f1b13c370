#include "core/world/sensors.h"

#include <cmath>
#include <vector>

#include "core/base/random.h"
#include "core/world/environment.h"
#include "core/world/vehicle.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

constexpr double kR = 3.0;  // docs/model.md §2 default sensor range
constexpr double kWt = 0.5;
const double kS2 = std::sqrt(2.0);

SensorModel Model(const Environment& env) {
  auto model = SensorModel::Create(VehicleGeometry(), env);
  EXPECT_TRUE(model.ok()) << model.status();
  return *std::move(model);
}

Vec2 Unit(double x, double y) {
  const double n = std::hypot(x, y);
  return {x / n, y / n};
}

// Table 2.1, straight wall (fills y < 0.5).
TEST(SensorRulesTest, StraightWall) {
  const SensorModel m = Model(StraightWall(kWt));
  // Row 1: outside, pointing at the wall.
  EXPECT_NEAR(m.ReadBeam({0, 2}, {0, -1}, {}), 1.5, 1e-15);
  EXPECT_NEAR(m.ReadBeam({0, 1.5}, Unit(1, -1), {}), kS2, 1e-14);
  // Outside, pointing away: nothing within R.
  EXPECT_EQ(m.ReadBeam({0, 2}, {0, 1}, {}), kR);
  // Clamp at +R.
  EXPECT_EQ(m.ReadBeam({0, 10}, {0, -1}, {}), kR);
  // Rule 1: in the wall, pointing in: minus the backward distance.
  EXPECT_NEAR(m.ReadBeam({0, 0.2}, {0, -1}, {}), -0.3, 1e-15);
  EXPECT_NEAR(m.ReadBeam({0, 0.2}, Unit(1, -1), {}), -0.3 * kS2, 1e-14);
  // Clamp at -R.
  EXPECT_EQ(m.ReadBeam({0, -5}, {0, -1}, {}), -kR);
  // In the wall pointing out, and parallel inside one wall only (rule 3
  // needs two walls): rule 4, nothing met.
  EXPECT_EQ(m.ReadBeam({0, 0.2}, {0, 1}, {}), kR);
  EXPECT_EQ(m.ReadBeam({0, 0.2}, {1, 0}, {}), kR);
  // On the face: pointing in reads 0, pointing out sees nothing.
  EXPECT_EQ(m.ReadBeam({0, 0.5}, {0, -1}, {}), 0.0);
  EXPECT_EQ(m.ReadBeam({0, 0.5}, {0, 1}, {}), kR);
}

// Table 2.1, L-shaped wall (y < 0.5 and x < 0.5).
TEST(SensorRulesTest, LShapedWall) {
  const SensorModel m = Model(LShapedWall(kWt));
  // In both walls, pointing into one.
  EXPECT_NEAR(m.ReadBeam({0.2, 0.3}, {0, -1}, {}), -0.2, 1e-15);
  // In both, pointing into both: the largest backward distance.
  EXPECT_NEAR(m.ReadBeam({0.2, 0.3}, Unit(-1, -1), {}), -0.3 * kS2, 1e-14);
  // In both, pointing into neither, parallel to one: rule 3, -R.
  EXPECT_EQ(m.ReadBeam({0.2, 0.3}, {0, 1}, {}), -kR);
  EXPECT_EQ(m.ReadBeam({0.2, 0.3}, {1, 0}, {}), -kR);
  // In both, pointing into neither, not parallel: nothing met.
  EXPECT_EQ(m.ReadBeam({0.2, 0.3}, Unit(1, 1), {}), kR);
  // In one wall, pointing at the other: Table 2.1 wins, the distance to
  // the other wall's face.
  EXPECT_NEAR(m.ReadBeam({2, 0.3}, {-1, 0}, {}), 1.5, 1e-15);
  // In one wall, pointing into it and at the other.
  EXPECT_NEAR(m.ReadBeam({2, 0.3}, Unit(-1, -1), {}), -0.2 * kS2, 1e-14);
  // Outside both, towards the corner: the nearer face.
  EXPECT_NEAR(m.ReadBeam({2, 2}, Unit(-1, -1), {}), 1.5 * kS2, 1e-14);
  EXPECT_NEAR(m.ReadBeam({1.5, 2}, Unit(-1, -1), {}), kS2, 1e-14);
}

// The obstacle at (5, 5, 0) covers x in [3, 5.5], y in [4.5, 5.5].
TEST(SensorRulesTest, ObstructingVehicles) {
  const SensorModel m = Model(StraightWall(kWt));
  const Pose a{5, 5, 0};
  EXPECT_NEAR(m.ReadBeam({4, 2.5}, {0, 1}, {a}), 2.0, 1e-15);
  // Two vehicles: the nearer one wins, in either order. b covers
  // x in [2, 4.5], y in [3, 4].
  const Pose b{4, 3.5, 0};
  EXPECT_NEAR(m.ReadBeam({4, 2.5}, {0, 1}, {a, b}), 0.5, 1e-15);
  EXPECT_NEAR(m.ReadBeam({4, 2.5}, {0, 1}, {b, a}), 0.5, 1e-15);
  // Rule 2: strictly inside, minus the backward exit distance.
  EXPECT_NEAR(m.ReadBeam({4, 4.8}, {0, 1}, {a}), -0.3, 1e-14);
  EXPECT_NEAR(m.ReadBeam({4, 4.8}, {1, 0}, {a}), -1.0, 1e-14);
  EXPECT_NEAR(m.ReadBeam({4, 4.8}, Unit(1, 1), {a}), -0.3 * kS2, 1e-14);
  // Inside two overlapping vehicles: the largest. c covers x in [2.5, 5].
  const Pose c{4.5, 5, 0};
  EXPECT_NEAR(m.ReadBeam({4, 4.8}, {1, 0}, {a, c}), -1.5, 1e-14);
  // A rotated vehicle: (4, 2, pi/2) covers x in [3.5, 4.5], y in [0, 2.5].
  EXPECT_NEAR(m.ReadBeam({1, 1}, {1, 0}, {{4, 2, kPi / 2}}), 2.5, 1e-12);
  // Beam through a corner (3, 5.5) only: closed sides meet it.
  EXPECT_NEAR(m.ReadBeam({2, 4.5}, Unit(1, 1), {a}), kS2, 1e-14);
  EXPECT_EQ(m.ReadBeam({2, 4.5 + 1e-9}, Unit(1, 1), {a}), kR);
  // On a side pointing in reads 0.
  EXPECT_EQ(m.ReadBeam({4, 4.5}, {0, 1}, {a}), 0.0);
  const double top = m.ReadBeam({4, 5.5}, {0, -1}, {a});
  EXPECT_EQ(top, 0.0);
  EXPECT_FALSE(std::signbit(top));
  // On a side pointing out: not inside, nothing met in free space.
  const SensorModel free_space = Model(Environment{"empty", {}});
  EXPECT_EQ(free_space.ReadBeam({4, 4.5}, {0, -1}, {a}), kR);
  // Clamp at +R beyond a vehicle.
  // Clamp at +R: the vehicle is 4.5 away.
  EXPECT_EQ(free_space.ReadBeam({4, 0}, {0, 1}, {a}), kR);
  EXPECT_NEAR(free_space.ReadBeam({4, 1.6}, {0, 1}, {a}), 2.9, 1e-15);
}

TEST(SensorRulesTest, RuleOrder) {
  const SensorModel m = Model(StraightWall(kWt));
  // In the wall seeing a vehicle: rule 4, the vehicle's near side.
  EXPECT_NEAR(m.ReadBeam({4, 0.3}, {0, 1}, {{5, 2, 0}}), 1.2, 1e-15);
  // In the wall pointing in and inside a vehicle: rule 1 before rule 2.
  // (Rule 2 alone would give -0.7, the exit at y = 1.)
  EXPECT_NEAR(m.ReadBeam({4, 0.3}, {0, -1}, {{5, 0.5, 0}}), -0.2, 1e-15);
  // Rule 2 before rule 3: in both walls of the L, parallel to one, inside
  // the vehicle (1, 0.3, 0) (x in [-1, 1.5], y in [-0.2, 0.8]).
  const SensorModel l = Model(LShapedWall(kWt));
  EXPECT_NEAR(l.ReadBeam({0.2, 0.3}, {0, 1}, {{1, 0.3, 0}}), -0.5, 1e-15);
}

TEST(SensorModelTest, WholeVehicleAndNotItsOwnObstacle) {
  const SensorModel m = Model(StraightWall(kWt));
  std::vector<double> r(34);
  m.ComputeReadings({0, 2, 0}, {}, absl::MakeSpan(r));
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(r[i], 1.0, 1e-15) << i;
  for (int i = 12; i < 34; ++i) EXPECT_EQ(r[i], kR) << i;
  // Heading down (theta = -pi/2): the front sensors face the wall at
  // distance y - 0.5 - 0.5 = 1.0; the rear ones see nothing.
  m.ComputeReadings({3, 2, -kPi / 2}, {}, absl::MakeSpan(r));
  for (int i = 24; i < 29; ++i) EXPECT_NEAR(r[i], 1.0, 1e-12) << i;
  for (int i = 29; i < 34; ++i) EXPECT_EQ(r[i], kR) << i;
}

// docs/model.md §4 check: seed eq. 2.3 for the right sensors.
TEST(SensorModelTest, SeedEquation23) {
  const SensorModel m = Model(StraightWall(kWt));
  Rng rng(7);
  std::vector<double> r(34);
  const double sep = 2.5 / 12;
  int checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Pose pose{Uniform(rng, 0, 6), Uniform(rng, kWt - 3, kWt + 5),
                    Uniform(rng, -kPi, kPi)};
    if (!(std::cos(pose.theta) > 1e-12)) continue;
    m.ComputeReadings(pose, {}, absl::MakeSpan(r));
    for (int n = 0; n < 12; ++n) {
      const double d = (pose.y - kWt) / std::cos(pose.theta) -
                       (2.0 - (n + 0.5) * sep) * std::tan(pose.theta) - 0.5;
      const double expected = std::min(kR, std::max(-kR, d));
      ASSERT_NEAR(r[n], expected, 1e-9 * (1 + std::abs(d)))
          << "pose " << pose.x << "," << pose.y << "," << pose.theta;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100000);
}

std::vector<Pose> RandomPoses(Rng& rng, int n) {
  std::vector<Pose> poses;
  for (int i = 0; i < n; ++i) {
    poses.push_back(
        {Uniform(rng, -1, 6), Uniform(rng, -1, 5), Uniform(rng, -kPi, kPi)});
  }
  return poses;
}

// `scenes` columns of three random poses each: the main vehicle's, then two
// obstructing vehicles'.
MatrixXd RandomScenes(Rng& rng, int scenes) {
  MatrixXd in(9, scenes);
  for (int s = 0; s < scenes; ++s) {
    const std::vector<Pose> p = RandomPoses(rng, 3);
    for (int k = 0; k < 3; ++k)
      in.col(s).segment(3 * k, 3) << p[k].x, p[k].y, p[k].theta;
  }
  return in;
}

TEST(SensorPropertiesTest, ReadingsWithinRange) {
  const SensorModel m = Model(LShapedWall(kWt));
  Rng rng(3);
  std::vector<double> r(34);
  for (int trial = 0; trial < 3000; ++trial) {
    const std::vector<Pose> p = RandomPoses(rng, 3);
    m.ComputeReadings(p[0], {p[1], p[2]}, absl::MakeSpan(r));
    for (double v : r) {
      ASSERT_GE(v, -kR);
      ASSERT_LE(v, kR);
    }
  }
}

TEST(SensorPropertiesTest, TranslationAlongStraightWall) {
  const SensorModel m = Model(StraightWall(kWt));
  Rng rng(4);
  std::vector<double> r1(34), r2(34);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<Pose> p = RandomPoses(rng, 3);
    m.ComputeReadings(p[0], {p[1], p[2]}, absl::MakeSpan(r1));
    const double dx = Uniform(rng, -10, 10);
    for (Pose& q : p) q.x += dx;
    m.ComputeReadings(p[0], {p[1], p[2]}, absl::MakeSpan(r2));
    for (int i = 0; i < 34; ++i) ASSERT_NEAR(r1[i], r2[i], 1e-9) << i;
  }
}

TEST(SensorPropertiesTest, RigidMotionOfWholeScene) {
  const Environment env = LShapedWall(kWt);
  const SensorModel m = Model(env);
  Rng rng(5);
  std::vector<double> r1(34), r2(34);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<Pose> p = RandomPoses(rng, 2);
    m.ComputeReadings(p[0], {p[1]}, absl::MakeSpan(r1));
    const double angle = Uniform(rng, -kPi, kPi);
    const Vec2 shift{Uniform(rng, -5, 5), Uniform(rng, -5, 5)};
    const SensorModel moved = Model(TransformEnvironment(env, angle, shift));
    const double c = std::cos(angle), s = std::sin(angle);
    for (Pose& q : p) {
      q = {c * q.x - s * q.y + shift.x, s * q.x + c * q.y + shift.y,
           q.theta + angle};
    }
    moved.ComputeReadings(p[0], {p[1]}, absl::MakeSpan(r2));
    for (int i = 0; i < 34; ++i) ASSERT_NEAR(r1[i], r2[i], 1e-9) << i;
  }
}

TEST(SensorModelTest, BatchEqualsPerScene) {
  const SensorModel m = Model(LShapedWall(kWt));
  Rng rng(6);
  const int scenes = 300;
  const MatrixXd in = RandomScenes(rng, scenes);
  MatrixXd out(34, scenes);
  m.ComputeReadingsBatch(in, out);
  std::vector<double> r(34);
  for (int s = 0; s < scenes; ++s) {
    m.ComputeReadings(
        {in(0, s), in(1, s), in(2, s)},
        {{in(3, s), in(4, s), in(5, s)}, {in(6, s), in(7, s), in(8, s)}},
        absl::MakeSpan(r));
    for (int i = 0; i < 34; ++i) ASSERT_EQ(out(i, s), r[i]);
  }
}

// The readings among the walls alone and among the vehicles alone, and
// their combination, on hand-worked beams of RuleOrder and
// ObstructingVehicles.
TEST(SplitReadingsTest, CombineFollowsTheRuleOrder) {
  const SensorModel walls = Model(StraightWall(kWt));
  const SensorModel no_walls = Model(Environment{"empty", {}});
  // In the wall pointing in, inside a vehicle: the walls' -0.2 (rule 1)
  // over the vehicle's -0.7.
  EXPECT_NEAR(walls.ReadBeam({4, 0.3}, {0, -1}, {}), -0.2, 1e-15);
  EXPECT_NEAR(no_walls.ReadBeam({4, 0.3}, {0, -1}, {{5, 0.5, 0}}), -0.7, 1e-14);
  EXPECT_EQ(CombineSplitReadings(-0.2, -0.7), -0.2);
  // In the wall pointing out, seeing a vehicle: the walls see nothing (R),
  // the vehicle is 1.2 away.
  EXPECT_EQ(walls.ReadBeam({4, 0.3}, {0, 1}, {}), kR);
  EXPECT_NEAR(no_walls.ReadBeam({4, 0.3}, {0, 1}, {{5, 2, 0}}), 1.2, 1e-15);
  EXPECT_EQ(CombineSplitReadings(kR, 1.2), 1.2);
  // Outside the wall, inside a vehicle: the vehicle's -0.3.
  EXPECT_EQ(walls.ReadBeam({4, 4.8}, {0, 1}, {}), kR);
  EXPECT_EQ(CombineSplitReadings(kR, -0.3), -0.3);
  // A wall nearer than a vehicle, and the other way round.
  EXPECT_EQ(CombineSplitReadings(1.5, 2.0), 1.5);
  EXPECT_EQ(CombineSplitReadings(2.0, 0.5), 0.5);
  // On a face pointing in reads 0 whatever the vehicles.
  EXPECT_EQ(CombineSplitReadings(0.0, -0.4), -0.4);
  EXPECT_EQ(CombineSplitReadings(0.0, 1.0), 0.0);
}

// Over random scenes in the L, where vehicles overlap each other, the walls
// and the main vehicle: the combination is the reading, bit for bit, and
// neither part alone is.
TEST(SplitReadingsTest, CombinationIsTheReadingOnRandomScenes) {
  const SensorModel m = Model(LShapedWall(kWt));
  const SensorModel walls_only = Model(LShapedWall(kWt));
  const SensorModel no_walls = Model(Environment{"empty", {}});
  Rng rng(11);
  const int scenes = 3000;
  const MatrixXd in = RandomScenes(rng, scenes);
  const MatrixXd main_only = in.topRows(3);
  MatrixXd full(34, scenes), walls(34, scenes), vehicles(34, scenes);
  m.ComputeReadingsBatch(in, full);
  m.ComputeSplitReadingsBatch(in, walls, vehicles);
  // Each part is the reading of a world with only that part in it.
  MatrixXd expected_walls(34, scenes), expected_vehicles(34, scenes);
  walls_only.ComputeReadingsBatch(main_only, expected_walls);
  no_walls.ComputeReadingsBatch(in, expected_vehicles);
  ASSERT_EQ(walls, expected_walls);
  ASSERT_EQ(vehicles, expected_vehicles);
  int walls_differ = 0, vehicles_differ = 0, inside_vehicle = 0;
  for (int s = 0; s < scenes; ++s) {
    for (int i = 0; i < 34; ++i) {
      ASSERT_EQ(CombineSplitReadings(walls(i, s), vehicles(i, s)), full(i, s))
          << "scene " << s << " sensor " << i;
      walls_differ += walls(i, s) != full(i, s);
      vehicles_differ += vehicles(i, s) != full(i, s);
      inside_vehicle += vehicles(i, s) < 0 && walls(i, s) >= 0;
    }
  }
  // The scenes exercise every branch: vehicles nearer than walls, walls
  // nearer than vehicles, sensors inside vehicles.
  EXPECT_GT(walls_differ, 1000);
  EXPECT_GT(vehicles_differ, 1000);
  EXPECT_GT(inside_vehicle, 100);
}

TEST(SensorModelTest, ManyObstaclesBeyondInlineBuffer) {
  const SensorModel m = Model(Environment{"empty", {}});
  // 20 vehicles stacked far away plus one in front of the front sensors.
  std::vector<Pose> obstacles(20, Pose{100, 100, 0});
  obstacles.push_back({4.0, 0, 0});  // covers x in [2, 4.5]
  std::vector<double> r(34);
  m.ComputeReadings({0, 0, 0}, obstacles, absl::MakeSpan(r));
  for (int i = 24; i < 29; ++i) EXPECT_NEAR(r[i], 1.5, 1e-15);
  EXPECT_EQ(r[0], kR);
}

}  // namespace
}  // namespace roboemu

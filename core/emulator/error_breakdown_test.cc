#include "core/emulator/error_breakdown.h"

#include <vector>

#include "core/base/random.h"
#include "core/emulator/patterns.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

constexpr int kNearJump = static_cast<int>(ReadingClass::kNearJump);
constexpr int kObstructed = static_cast<int>(ReadingClass::kObstructed);
constexpr int kRest = static_cast<int>(ReadingClass::kRest);

EmulatorSpec Standard(const char* name) {
  absl::StatusOr<EmulatorSpec> spec = StandardEmulatorSpec(name);
  EXPECT_TRUE(spec.ok()) << spec.status();
  return *spec;
}

Eigen::MatrixXi Classify(const EmulatorSpec& spec,
                         const std::vector<double>& scene) {
  MatrixXd inputs = Eigen::Map<const MatrixXd>(
      scene.data(), static_cast<Eigen::Index>(scene.size()), 1);
  absl::StatusOr<Eigen::MatrixXi> classes = ClassifyReadings(spec, inputs);
  EXPECT_TRUE(classes.ok()) << classes.status();
  return classes.ok() ? *classes : Eigen::MatrixXi();
}

// Vehicle at y = 2 heading along the wall (face y = 0.5): the right beams
// read 1 m and move by at most ~0.25 m (0.08 scaled) for a 2 % step of y or
// theta; every other beam reads R and keeps reading R (the wall is more than
// 8 m away along a beam tilted by 2 % of 2 pi).
TEST(ClassifyReadingsTest, VehicleClearOfTheWallHasNoJumps) {
  const Eigen::MatrixXi classes = Classify(Standard("en1"), {3, 2, 0});
  ASSERT_EQ(classes.rows(), 34);
  for (int o = 0; o < 34; ++o) EXPECT_EQ(classes(o, 0), kRest) << "r" << o;
}

// Vehicle at y = 0 heading along the wall: the front and rear sensors lie
// in the wall with their beams parallel to its face, reading R; a 2 % turn
// one way points them into the wall (minus a backward distance of 1.3 m or
// more), a jump of over 1.4 scaled. The right beams (in the wall, pointing
// in, reading -1 m) and the left ones (on the face, pointing out, reading R)
// change smoothly.
TEST(ClassifyReadingsTest, BeamsParallelInsideTheWallAreNearAJump) {
  const Eigen::MatrixXi classes = Classify(Standard("en1"), {3, 0, 0});
  ASSERT_EQ(classes.rows(), 34);
  for (int o = 0; o < 24; ++o) EXPECT_EQ(classes(o, 0), kRest) << "r" << o;
  for (int o = 24; o < 34; ++o) {
    EXPECT_EQ(classes(o, 0), kNearJump) << "r" << o;
  }
}

// Main vehicle at (3, 2, 0); the other one at (3.5, 3.5, 0) covers
// x in [1.5, 4], y in [3, 4], so the left beams (from y = 2.5, up) of the
// sensors at x = 2.15 ... 3.40 (n = 5 ... 11) read 0.5 m instead of R, far
// from the obstacle's rear edge. The right beams see only the wall.
TEST(ClassifyReadingsTest, BeamsTheOtherVehicleBlocksAreObstructed) {
  const Eigen::MatrixXi classes =
      Classify(Standard("en3"), {3, 2, 0, 3.5, 3.5, 0});
  ASSERT_EQ(classes.rows(), 34);
  for (int o = 0; o < 12; ++o) EXPECT_EQ(classes(o, 0), kRest) << "r" << o;
  for (int o = 12 + 5; o < 24; ++o) {
    EXPECT_EQ(classes(o, 0), kObstructed) << "r" << o;
  }
}

TEST(ClassifyReadingsTest, DynamicsSmallPositiveAnglesAreNearTheJump) {
  const EmulatorSpec dyn1 = Standard("dyn1");
  EXPECT_EQ(Classify(dyn1, {1, 1, 0.005}), Eigen::MatrixXi::Constant(3, 1, 0));
  EXPECT_EQ(Classify(dyn1, {1, -1, 0.3}),
            Eigen::MatrixXi::Constant(3, 1, kRest));
  EXPECT_EQ(Classify(dyn1, {1, 1, 0}), Eigen::MatrixXi::Constant(3, 1, kRest));
}

TEST(ClassifyReadingsTest, WrongInputRowsIsInvalidArgument) {
  absl::StatusOr<Eigen::MatrixXi> classes =
      ClassifyReadings(Standard("en1"), MatrixXd::Zero(6, 2));
  EXPECT_EQ(classes.status().code(), absl::StatusCode::kInvalidArgument);
}

// Four readings: errors 1, 2 (near a jump), 1 (obstructed), 0 (rest):
// squared 1 + 4 + 1 + 0 = 6.
TEST(BreakDownErrorTest, SharesOfHandComputedErrors) {
  Eigen::MatrixXi classes(2, 2);
  classes << kNearJump, kObstructed, kNearJump, kRest;
  MatrixXd targets(2, 2), outputs(2, 2);
  targets << 0.5, 0.25, -0.5, 0.75;
  outputs << -0.5, -0.75, 1.5, 0.75;
  absl::StatusOr<ErrorBreakdown> b = BreakDownError(classes, targets, outputs);
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(b->readings, 4);
  EXPECT_DOUBLE_EQ(b->sum_squared_error, 6);
  EXPECT_DOUBLE_EQ(b->error_share[kNearJump], 5.0 / 6);
  EXPECT_DOUBLE_EQ(b->error_share[kObstructed], 1.0 / 6);
  EXPECT_DOUBLE_EQ(b->error_share[kRest], 0);
  EXPECT_DOUBLE_EQ(b->reading_share[kNearJump], 0.5);
  EXPECT_DOUBLE_EQ(b->reading_share[kObstructed], 0.25);
  EXPECT_DOUBLE_EQ(b->reading_share[kRest], 0.25);
}

TEST(BreakDownErrorTest, MismatchedShapesAndBadClassesAreInvalidArgument) {
  EXPECT_EQ(BreakDownError(Eigen::MatrixXi::Zero(2, 2), MatrixXd::Zero(2, 3),
                           MatrixXd::Zero(2, 3))
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(BreakDownError(Eigen::MatrixXi::Constant(1, 1, 3),
                           MatrixXd::Zero(1, 1), MatrixXd::Ones(1, 1))
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
}

// On random en3 scenes with a made-up emulator (the exact readings plus an
// offset) both share arrays sum to 1 and every reading has a class.
TEST(ComputeErrorBreakdownTest, SharesSumToOneOnRandomScenes) {
  const EmulatorSpec en3 = Standard("en3");
  absl::StatusOr<std::unique_ptr<EmulatorPatternSource>> source =
      EmulatorPatternSource::Create(en3);
  ASSERT_TRUE(source.ok()) << source.status();
  Rng rng(7);
  MatrixXd inputs, targets;
  (*source)->DrawPhysical(40, rng, &inputs, &targets);
  MatrixXd outputs = targets.array() + 0.1;
  absl::StatusOr<ErrorBreakdown> b =
      ComputeErrorBreakdown(en3, inputs, targets, outputs);
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(b->readings, 34 * 40);
  // A 0.1 m offset is 0.1/3 scaled on every reading.
  EXPECT_NEAR(b->sum_squared_error, 34 * 40 * (0.1 / 3) * (0.1 / 3), 1e-9);
  double readings = 0, errors = 0;
  for (int c = 0; c < kNumReadingClasses; ++c) {
    readings += b->reading_share[c];
    errors += b->error_share[c];
    // Equal errors everywhere: each class carries its share of readings.
    EXPECT_NEAR(b->error_share[c], b->reading_share[c], 1e-12);
  }
  EXPECT_NEAR(readings, 1, 1e-12);
  EXPECT_NEAR(errors, 1, 1e-12);
}

}  // namespace
}  // namespace roboemu

#include "core/training/metrics.h"

#include <cmath>

#include "gtest/gtest.h"

namespace roboemu {
namespace {

TEST(MetricsTest, RmsPctHandWorked) {
  MatrixXd d(2, 2), y(2, 2);
  d << 0.0, 0.5, -0.5, 1.0;
  y << 0.1, 0.5, -0.5, 0.7;
  // Errors 0.1, 0, 0, 0.3: mean square 0.1/4 = 0.025.
  EXPECT_NEAR(RmsPct(d, y), 100.0 * std::sqrt(0.025), 1e-12);
}

TEST(MetricsTest, PerOutputHandWorked) {
  MatrixXd d(2, 2), y(2, 2);
  d << 0.0, 0.0, 1.0, 1.0;
  y << 0.3, -0.4, 1.0, 1.0;
  const VectorXd per = RmsPctPerOutput(d, y);
  ASSERT_EQ(per.size(), 2);
  EXPECT_NEAR(per(0), 100.0 * std::sqrt((0.09 + 0.16) / 2), 1e-12);
  EXPECT_EQ(per(1), 0.0);
}

TEST(MetricsTest, ConstantPredictorUsesTrainingMeans) {
  MatrixXd train(1, 2), test(1, 2);
  train << 0.2, 0.6;  // mean 0.4
  test << 0.4, 1.0;   // errors 0, 0.6
  EXPECT_NEAR(ConstantPredictorRmsPct(train, test), 100.0 * std::sqrt(0.36 / 2),
              1e-12);
}

TEST(MetricsTest, PerfectPredictionIsZero) {
  MatrixXd d = MatrixXd::Random(3, 5);
  EXPECT_EQ(RmsPct(d, d), 0.0);
}

}  // namespace
}  // namespace roboemu

// The controllers' comparison table (controllers.md): its columns, the
// sensor emulators' Jacobian error and the comparison of a weaker emulator
// with the best one.
#include "client/reproduce_controllers.h"

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/emulator/jacobian_accuracy.h"
#include "core/emulator/test_emulators.h"
#include "core/emulator/trained_emulator.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu::client {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ControllerRow Row(const std::string& task, const std::string& controller,
                  double rms_pct, double jacobian_pct, double seconds,
                  double success, double collisions, double error) {
  return ControllerRow{task,    controller, rms_pct,    jacobian_pct,
                       seconds, success,    collisions, error};
}

TEST(ControllerReportTest, PutsTheJacobianErrorNextToTheTestRms) {
  ControllerReproduceOptions o;
  o.scenes = 1000;
  o.seed = 1;
  const std::vector<ControllerRow> rows = {
      Row("follow_wall", "best_en1 + best_dyn1", 0.5, 12.5, 365, 1.0, 0.0,
          0.004),
      Row("follow_wall", "en1v10 + best_dyn1 (weaker)", 2.0, 50.0, 300, 0.9,
          0.02, 0.05),
      Row("follow_wall", "analytical", kNaN, kNaN, 60, 1.0, 0.0, 0.006),
      Row("follow_wall", "rule baseline", kNaN, kNaN, 0, 0.987, 0.0, 0.03)};
  const std::string report = ControllerReport(o, rows);
  EXPECT_THAT(report,
              HasSubstr("| task | trained through | sensor test rms_pct | "
                        "sensor Jacobian error | train s | success | "
                        "collisions | task error |\n"
                        "|---|---|---|---|---|---|---|---|\n"));
  EXPECT_THAT(report, HasSubstr("| follow_wall | best_en1 + best_dyn1 | "
                                "0.5 % | 12.5 % | 365 | 100.0 % | 0.0 % | "
                                "0.004 |\n"));
  EXPECT_THAT(report, HasSubstr("| follow_wall | analytical | - | - | 60 | "
                                "100.0 % | 0.0 % | 0.006 |\n"));
  EXPECT_THAT(report, HasSubstr("| follow_wall | rule baseline | - | - | - | "
                                "98.7 % | 0.0 % | 0.03 |\n"));
  // 2.0 / 0.5 = 4 times the rms, 50 / 12.5 = 4 times the Jacobian error.
  EXPECT_THAT(report,
              HasSubstr("follow_wall: the sensor emulator of \"en1v10 + "
                        "best_dyn1 (weaker)\" has 4 times the test rms_pct "
                        "(2 % against 0.5 %) and 4 times the Jacobian error "
                        "(50 % against 12.5 %) of \"best_en1 + best_dyn1\"; "
                        "its controller succeeded on 90.0 % of the scenes "
                        "against 100.0 %, with 2.0 % collisions against "
                        "0.0 %.\n"));
}

TEST(ControllerReportTest, ComparesOnlyWithinATask) {
  const std::vector<ControllerRow> rows = {
      Row("follow_wall", "best_en1 + best_dyn1", 0.5, 12.5, 365, 1.0, 0.0,
          0.004),
      Row("pass", "best_en3 + best_dyn1", 1.0, 20.0, 500, 0.99, 0.0, 25.0)};
  EXPECT_THAT(ControllerReport(ControllerReproduceOptions(), rows),
              Not(HasSubstr("times the test rms_pct")));
}

// The column is the core measure of the exported text, as a percentage.
TEST(JacobianErrorPctTest, MeasuresTheExportedEmulator) {
  auto emulator = TrainedEmulator::Create(test_emulators::TinySpec(),
                                          test_emulators::TinyNetwork());
  ASSERT_TRUE(emulator.ok()) << emulator.status();
  JacobianAccuracyOptions options;
  options.points = 50;
  auto direct = MeasureJacobianAccuracy(**emulator, options);
  ASSERT_TRUE(direct.ok()) << direct.status();
  ASSERT_GT(direct->overall, 0.0);
  auto pct = JacobianErrorPct((*emulator)->Serialize(), options);
  ASSERT_TRUE(pct.ok()) << pct.status();
  EXPECT_EQ(*pct, 100 * direct->overall);
}

TEST(JacobianErrorPctTest, RejectsTextThatIsNoEmulator) {
  EXPECT_FALSE(
      JacobianErrorPct("not an emulator", JacobianAccuracyOptions()).ok());
}

}  // namespace
}  // namespace roboemu::client

// The pure parts of `roboemu reproduce`: Quantile, the Figure 4.1
// aggregation over seeds, the local evaluation (large test set and the
// 10-pattern draws), the error breakdown on hand-made scenes, the report's
// markdown and CSV files and its SVG charts.
#include "client/reproduce_report.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/job_runner.h"
#include "client/local_evaluation.h"
#include "client/report_charts.h"
#include "core/base/random.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/error_breakdown.h"
#include "core/emulator/patterns.h"
#include "core/emulator/scaling.h"
#include "core/emulator/test_emulators.h"
#include "core/emulator/trained_emulator.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/svg_elements.h"
#include "tests/testing/temp_dir.h"

namespace roboemu::client {
namespace {

using ::roboemu::testing::ReadFile;
using ::roboemu::testing::WriteFile;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr int kNearJump = static_cast<int>(ReadingClass::kNearJump);
constexpr int kObstructed = static_cast<int>(ReadingClass::kObstructed);
constexpr int kRest = static_cast<int>(ReadingClass::kRest);

// What SvgElements reports of the chart `svg`.
std::vector<std::string> ChartElements(const roboemu::testing::TempDir& dir,
                                       const std::string& svg) {
  const std::string svg_path = dir.File("chart.svg");
  WriteFile(svg_path, svg);
  return roboemu::testing::SvgElements(dir, svg_path);
}

// ---------------------------------------------------------------- Quantile

TEST(QuantileTest, LinearInterpolationBetweenOrderStatistics) {
  // Sorted: 1 2 3 10. q * (n - 1): 0.5 -> 1.5, 0.1 -> 0.3, 0.9 -> 2.7.
  const std::vector<double> v = {3, 1, 10, 2};
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 2.5);  // 2 + 0.5 * (3 - 2)
  EXPECT_DOUBLE_EQ(Quantile(v, 0.1), 1.3);  // 1 + 0.3 * (2 - 1)
  EXPECT_DOUBLE_EQ(Quantile(v, 0.9), 7.9);  // 3 + 0.7 * (10 - 3)
  EXPECT_DOUBLE_EQ(Quantile(v, 0), 1);
  EXPECT_DOUBLE_EQ(Quantile(v, 1), 10);
  EXPECT_DOUBLE_EQ(Quantile({4, 8, 6}, 0.5), 6);  // odd count: the middle
  EXPECT_DOUBLE_EQ(Quantile({7}, 0.9), 7);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
}

// ------------------------------------------------------- BuildFigureTable

Curve MakeCurve(std::vector<double> cycles, std::vector<double> train) {
  Curve c;
  c.cycle = std::move(cycles);
  c.train_rms_pct = std::move(train);
  c.test_rms_pct.assign(c.cycle.size(), NAN);
  return c;
}

JobOutcome Run(std::vector<double> cycles, std::vector<double> train) {
  JobOutcome run;
  run.curve = MakeCurve(std::move(cycles), std::move(train));
  return run;
}

// en1v4: three seeds, the third stopped before cycle 30; en1v5: two seeds.
std::vector<FigureSeries> SmallFigure() {
  FigureSeries a{"en1v4",
                 {Run({10, 20, 30}, {4, 2, 1}), Run({10, 20, 30}, {8, 3, 0.5}),
                  Run({10, 20}, {6, 2.5})}};
  FigureSeries b{"en1v5",
                 {Run({10, 20, 30}, {5, 4, 3}), Run({10, 20, 30}, {7, 2, 1})}};
  return {a, b};
}

TEST(BuildFigureTableTest, MedianMinMaxOverSeedsAtTheCommonCycles) {
  const FigureTable t = BuildFigureTable(SmallFigure());
  EXPECT_THAT(t.header,
              ElementsAre("cycle", "en1v4_median", "en1v4_min", "en1v4_max",
                          "en1v5_median", "en1v5_min", "en1v5_max"));
  // Cycle 30 is missing from one run: only 10 and 20 are common.
  ASSERT_EQ(t.rows.size(), 2u);
  // Cycle 10: en1v4 {4, 8, 6} -> 6, 4, 8; en1v5 {5, 7} -> 6, 5, 7.
  EXPECT_THAT(t.rows[0], ElementsAre(10, 6, 4, 8, 6, 5, 7));
  // Cycle 20: en1v4 {2, 3, 2.5} -> 2.5, 2, 3; en1v5 {4, 2} -> 3, 2, 4.
  EXPECT_THAT(t.rows[1], ElementsAre(20, 2.5, 2, 3, 3, 2, 4));
}

TEST(BuildFigureTableTest, NoSeriesIsJustTheCycleColumn) {
  const FigureTable t = BuildFigureTable({});
  EXPECT_THAT(t.header, ElementsAre("cycle"));
  EXPECT_TRUE(t.rows.empty());
}

// --------------------------------------------------------- error breakdown

EmulatorSpec Standard(const char* name) {
  absl::StatusOr<EmulatorSpec> spec = StandardEmulatorSpec(name);
  EXPECT_TRUE(spec.ok()) << spec.status();
  return *spec;
}

MatrixXd Scenes(const std::vector<std::vector<double>>& scenes) {
  MatrixXd inputs(scenes[0].size(), scenes.size());
  for (size_t p = 0; p < scenes.size(); ++p) {
    for (size_t i = 0; i < scenes[p].size(); ++i) inputs(i, p) = scenes[p][i];
  }
  return inputs;
}

// en1, two scenes (core/error_breakdown_test.cc works out their classes):
// at (3, 2, 0) every reading is clear of a jump; at (3, 0, 0) the front and
// rear sensors (r24 ... r33) lie in the wall with their beams parallel to
// it, near a jump. Errors of 0.1 m on r0 of both scenes and of 0.2 m on r30
// of the second: squared errors in the ratio 1 : 1 : 4 (every reading has
// the same range), so the jump carries 4/6 of the squared error.
TEST(ErrorBreakdownTest, SharesOfAHandMadeCaseNearAJump) {
  const EmulatorSpec spec = Standard("en1");
  const MatrixXd inputs = Scenes({{3, 2, 0}, {3, 0, 0}});
  MatrixXd targets;
  ASSERT_TRUE(ComputeModelOutputs(spec, inputs, &targets).ok());
  ASSERT_EQ(targets.rows(), 34);
  const LinearScaling scaling = OutputScaling(spec);
  for (int o = 1; o < 34; ++o) {
    ASSERT_DOUBLE_EQ(scaling.hi()(o) - scaling.lo()(o),
                     scaling.hi()(0) - scaling.lo()(0));
  }
  const double half = (scaling.hi()(0) - scaling.lo()(0)) / 2;
  MatrixXd outputs = targets;
  outputs(0, 0) += 0.1;
  outputs(0, 1) -= 0.1;
  outputs(30, 1) += 0.2;

  absl::StatusOr<Eigen::MatrixXi> classes = ClassifyReadings(spec, inputs);
  ASSERT_TRUE(classes.ok()) << classes.status();
  EXPECT_EQ((*classes)(0, 0), kRest);
  EXPECT_EQ((*classes)(0, 1), kRest);
  EXPECT_EQ((*classes)(30, 1), kNearJump);

  absl::StatusOr<ErrorBreakdown> b =
      ComputeErrorBreakdown(spec, inputs, targets, outputs);
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(b->readings, 68);
  EXPECT_DOUBLE_EQ(b->reading_share[kNearJump], 10.0 / 68);
  EXPECT_DOUBLE_EQ(b->reading_share[kObstructed], 0);
  EXPECT_DOUBLE_EQ(b->reading_share[kRest], 58.0 / 68);
  EXPECT_NEAR(b->error_share[kNearJump], 4.0 / 6, 1e-12);
  EXPECT_DOUBLE_EQ(b->error_share[kObstructed], 0);
  EXPECT_NEAR(b->error_share[kRest], 2.0 / 6, 1e-12);
  EXPECT_NEAR(b->sum_squared_error, (0.01 + 0.01 + 0.04) / (half * half),
              1e-12);
}

// en3: the other vehicle at (3.5, 3.5, 0) blocks the left beams r17 ...
// r23 of the main one at (3, 2, 0); r0 (right side, facing the wall) is
// clear. Equal errors on r20 and r0: half the squared error is obstructed.
TEST(ErrorBreakdownTest, SharesOfAHandMadeCaseWithAnObstruction) {
  const EmulatorSpec spec = Standard("en3");
  const MatrixXd inputs = Scenes({{3, 2, 0, 3.5, 3.5, 0}});
  MatrixXd targets;
  ASSERT_TRUE(ComputeModelOutputs(spec, inputs, &targets).ok());
  MatrixXd outputs = targets;
  outputs(20, 0) += 0.3;
  outputs(0, 0) -= 0.3;
  absl::StatusOr<ErrorBreakdown> b =
      ComputeErrorBreakdown(spec, inputs, targets, outputs);
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(b->readings, 34);
  // At least the 7 blocked left beams; the shares partition the readings.
  EXPECT_GE(b->reading_share[kObstructed], 7.0 / 34 - 1e-12);
  EXPECT_NEAR(b->reading_share[0] + b->reading_share[1] + b->reading_share[2],
              1, 1e-12);
  EXPECT_NEAR(b->error_share[kObstructed], 0.5, 1e-12);
  EXPECT_NEAR(b->error_share[kRest], 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(b->error_share[kNearJump], 0);
}

// ------------------------------------------------------- EvaluateLocally

// An en1 emulator whose network outputs the constant `scaled` on every
// output (every weight zero but the output biases).
std::string ConstantEmulator(double scaled) {
  const EmulatorSpec spec = Standard("en1");
  // Zero but for the output biases: every reading is `scaled`.
  NetworkWeights n = test_emulators::ConstantNetwork(3, 2, 34, 1, 0.0);
  n.weights.tail(34).setConstant(scaled);
  absl::StatusOr<std::shared_ptr<const TrainedEmulator>> e =
      TrainedEmulator::Create(spec, n);
  EXPECT_TRUE(e.ok()) << e.status();
  return e.ok() ? (*e)->Serialize() : "";
}

double RmsPctAgainstConstant(const MatrixXd& scaled_targets, double scaled,
                             Eigen::Index first, Eigen::Index count) {
  double sum = 0;
  for (Eigen::Index p = first; p < first + count; ++p) {
    for (Eigen::Index o = 0; o < scaled_targets.rows(); ++o) {
      const double d = scaled_targets(o, p) - scaled;
      sum += d * d;
    }
  }
  return 100 * std::sqrt(sum / (count * scaled_targets.rows()));
}

// Worked independently: the same stream of patterns (the large set first,
// then the draws), the error against the known constant output, and with
// 11 draws the 10th, 50th and 90th percentiles are exactly the 2nd, 6th and
// 10th smallest draw (q * (11 - 1) is a whole number).
TEST(EvaluateLocallyTest, MatchesAnIndependentComputation) {
  const double kScaled = 0.25;
  LocalEvaluationOptions options;
  options.test_patterns = 300;
  options.draws = 11;
  options.draw_size = 10;
  options.seed = 42;
  absl::StatusOr<LocalEvaluation> local =
      EvaluateLocally(ConstantEmulator(kScaled), options);
  ASSERT_TRUE(local.ok()) << local.status();

  const EmulatorSpec spec = Standard("en1");
  std::unique_ptr<EmulatorPatternSource> source =
      *EmulatorPatternSource::Create(spec);
  Rng rng(42);
  MatrixXd inputs, targets;
  source->DrawPhysical(300, rng, &inputs, &targets);
  const MatrixXd large = OutputScaling(spec).ToScaled(targets);
  EXPECT_NEAR(local->test_rms_pct,
              RmsPctAgainstConstant(large, kScaled, 0, 300), 1e-9);

  source->DrawPhysical(110, rng, &inputs, &targets);
  const MatrixXd small = OutputScaling(spec).ToScaled(targets);
  std::vector<double> draws;
  for (int d = 0; d < 11; ++d) {
    draws.push_back(RmsPctAgainstConstant(small, kScaled, 10 * d, 10));
  }
  std::sort(draws.begin(), draws.end());
  ASSERT_LT(draws[1], draws[9]);  // a spread to tell the percentiles apart
  EXPECT_NEAR(local->draw_p10, draws[1], 1e-9);
  EXPECT_NEAR(local->draw_median, draws[5], 1e-9);
  EXPECT_NEAR(local->draw_p90, draws[9], 1e-9);

  // The breakdown is of the same large set: its summed squared error gives
  // back the test rms_pct.
  EXPECT_EQ(local->breakdown.readings, 300 * 34);
  EXPECT_NEAR(100 * std::sqrt(local->breakdown.sum_squared_error /
                              local->breakdown.readings),
              local->test_rms_pct, 1e-9);
  double shares = 0;
  for (double s : local->breakdown.error_share) shares += s;
  EXPECT_NEAR(shares, 1, 1e-12);
}

TEST(EvaluateLocallyTest, BadOptionsAndTextAreErrors) {
  LocalEvaluationOptions options;
  options.draws = 0;
  absl::StatusOr<LocalEvaluation> local =
      EvaluateLocally(ConstantEmulator(0), options);
  ASSERT_FALSE(local.ok());
  EXPECT_EQ(local.status().code(), absl::StatusCode::kInvalidArgument);

  local = EvaluateLocally("roboemu-emulator 1\nname garbage\n",
                          LocalEvaluationOptions());
  ASSERT_FALSE(local.ok());
  EXPECT_EQ(local.status().code(), absl::StatusCode::kDataLoss);
}

// --------------------------------------------------------- report writers

EvaluatedModel SmallModel() {
  EvaluatedModel m;
  m.preset = "en1v10";
  m.emulator = "en1";
  v1::Job& job = m.outcome.job;
  job.set_id("job-1");
  job.set_model_id("model-1");
  job.set_cycles(1234);
  job.set_stop_reason(v1::STOP_REASON_MAX_CYCLES);
  job.set_elapsed_seconds(2.5);
  job.set_train_rms_pct(8.5);
  job.set_test_rms_pct(12.5);
  v1::Model& model = m.outcome.model;
  model.set_num_inputs(3);
  model.set_hidden_units(40);
  model.set_num_outputs(3);
  for (const char* name : {"r0", "r1", "r2"}) model.add_output_names(name);
  for (double v : {10.0, 20.5, 15.0}) model.add_test_rms_pct_per_output(v);
  m.local.test_rms_pct = 12;
  m.local.draw_median = 6;
  m.local.draw_p10 = 3;
  m.local.draw_p90 = 24;
  m.local.breakdown.readings = 102;
  m.local.breakdown.reading_share = {0.25, 0, 0.75};
  m.local.breakdown.error_share = {0.75, 0, 0.25};
  m.reference_rms_pct = 0.5;
  m.seed_cycles = 22661;
  return m;
}

ReproduceReport SmallReport() {
  ReproduceReport r;
  r.quick = true;
  r.seeds = 3;
  r.figure_cycles = 30;
  r.table_seconds = 6;
  r.test_patterns = 1000;
  r.draws = 200;
  r.figure = SmallFigure();
  r.table = {SmallModel()};
  r.total_seconds = 12;
  return r;
}

class WriteReproduceReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = dir_.File("report");
    const absl::Status status = WriteReproduceReport(SmallReport(), out_);
    ASSERT_TRUE(status.ok()) << status;
  }
  std::string Read(const std::string& name) {
    return ReadFile(absl::StrCat(out_, "/", name));
  }

  roboemu::testing::TempDir dir_;
  std::string out_;
};

TEST_F(WriteReproduceReportTest, FigureCsvIsTheAggregatedTable) {
  EXPECT_EQ(Read("figure_4_1.csv"),
            "cycle,en1v4_median,en1v4_min,en1v4_max,en1v5_median,en1v5_min,"
            "en1v5_max\n"
            "10,6,4,8,6,5,7\n"
            "20,2.5,2,3,3,2,4\n");
}

TEST_F(WriteReproduceReportTest, TableCsvAndMarkdown) {
  EXPECT_EQ(Read("table_4_1.csv"),
            "preset,job_id,model_id,emulator,shape,cycles,stop_reason,"
            "wall_seconds,train_rms_pct,test_rms_pct,worst_output,"
            "worst_output_rms_pct,local_test_rms_pct,draw10_median,draw10_p10,"
            "draw10_p90,seed_test_rms_pct\n"
            "en1v10,job-1,model-1,en1,3-40-3,1234,max_cycles,2.5,8.5,12.5,r1,"
            "20.5,12,6,3,24,0.5\n");
  EXPECT_EQ(
      Read("table_4_1.md"),
      "| model | shape | seed test % (10 patterns) | seed cycles | cycles "
      "| stop | wall s | train % | test % (1000 patterns) | worst output "
      "% |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n"
      "| en1v10 | 3-40-3 | 0.5 | 22661 | 1234 | max_cycles | 2.5 | 8.5 | "
      "12.5 | 20.5 (r1) |\n");
}

TEST_F(WriteReproduceReportTest, ErrorBreakdownCsv) {
  EXPECT_EQ(Read("error_breakdown.csv"),
            "preset,readings,near_jump_readings,near_jump_error,"
            "obstructed_readings,obstructed_error,rest_readings,rest_error\n"
            "en1v10,102,0.25,0.75,0,0,0.75,0.25\n");
}

TEST_F(WriteReproduceReportTest, ReportMarkdownSections) {
  const std::string md = Read("report.md");
  EXPECT_THAT(md, HasSubstr("(QUICK MODE: a first look)"));
  // Headline: the seed's numbers beside ours; the emulators not run read -.
  EXPECT_THAT(md, HasSubstr("| en1 | 0.94 | 12.5 | 6 |\n"));
  EXPECT_THAT(md, HasSubstr("| en2 | 9.68 | - | - |\n"));
  EXPECT_THAT(md, HasSubstr("## Figure 4.1\n"));
  EXPECT_THAT(md, HasSubstr("[controllers.md](controllers.md)"));
  EXPECT_THAT(md, HasSubstr("| preset | final median | min | max |\n"
                            "|---|---|---|---|\n"
                            "| en1v4 | 2.5 | 2 | 3 |\n"
                            "| en1v5 | 3 | 2 | 4 |\n"));
  EXPECT_THAT(md, HasSubstr("## Table 4.1\n\n| model | shape |"));
  EXPECT_THAT(md, HasSubstr("| en1v10 | 3-40-3 | 0.5 | 22661 | 1234 |"));
  EXPECT_THAT(md, HasSubstr("## The seed's protocol beside ours\n"));
  // 12 % on the large set; draws 6 (median), 3, 24; 6 / 12 = 0.5.
  EXPECT_THAT(md, HasSubstr("| en1v10 | 12 | 6 | 3 | 24 | 0.5 |\n"));
  EXPECT_THAT(md, HasSubstr("## Where the error sits\n"));
  EXPECT_THAT(
      md, HasSubstr("| en1v10 | 25.0 | 75.0 | 0.0 | 0.0 | 75.0 | 25.0 |\n"));
  // Plain words: 12.5 / 0.5 = 25x the seed; 6 / 12 and 3 / 12 of the large
  // set; en1v5 ends above en1v4 (3 > 2.5), so the ordering does not hold.
  EXPECT_THAT(md, HasSubstr("- **en1v10**: 12.5 % on 1000 patterns against the "
                            "seed's 0.5 % (25x)."));
  EXPECT_THAT(md, HasSubstr("reads 0.5x the large-set figure at the median "
                            "and 0.25x at the 10th percentile"));
  EXPECT_THAT(md, HasSubstr("readings near a jump are 25.0 % of its readings "
                            "and carry 75.0 % of the squared error"));
  EXPECT_THAT(md, HasSubstr("does not hold here after 30 cycles"));
  EXPECT_THAT(md, HasSubstr("en1v5 ends above en1v4"));
  // No --best: no best section and no best files.
  EXPECT_THAT(md, Not(HasSubstr("## Best recipes")));
  EXPECT_FALSE(std::ifstream(absl::StrCat(out_, "/best.csv")).good());
}

TEST_F(WriteReproduceReportTest, FigureSvgHasOneBandAndOneMedianPerSeries) {
  EXPECT_THAT(
      ChartElements(dir_, Read("figure_4_1.svg")),
      ElementsAre("polygon band en1v4 min-max", "polyline median en1v4 median",
                  "polygon band en1v5 min-max",
                  "polyline median en1v5 median"));
}

TEST(WriteReproduceReportErrorTest, UnwritableFolderIsAnError) {
  roboemu::testing::TempDir dir;
  WriteFile(dir.File("file"), "x");
  const absl::Status status =
      WriteReproduceReport(SmallReport(), dir.File("file/report"));
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(std::string(status.message()), HasSubstr("file/report"));
}

// An en1 per-sensor emulator (cos/sin headings: 4 network inputs, one
// output) with two hidden layers of 8, every weight zero.
std::string DeepPerSensorEmulator() {
  absl::StatusOr<std::shared_ptr<const TrainedEmulator>> e =
      TrainedEmulator::Create(Standard("en1"),
                              test_emulators::MakeEncoding(
                                  EmulatorForm::kPerSensor, /*cos_sin=*/true,
                                  /*relative=*/false),
                              test_emulators::ConstantNetwork(4, 8, 1, 2, 0.0));
  EXPECT_TRUE(e.ok()) << e.status();
  return e.ok() ? (*e)->Serialize() : "";
}

// The shape column is the exported network's, not the metadata's (which
// has no hidden_layers nor network_inputs / network_outputs).
TEST(WriteReproduceReportShapeTest, ShapeIsTheExportedNetworks) {
  roboemu::testing::TempDir dir;
  ReproduceReport r = SmallReport();
  r.table[0].outcome.serialized = ConstantEmulator(0);  // 3-2-34
  EvaluatedModel best = SmallModel();
  best.preset = "best_en1";
  best.reference_rms_pct = 1;
  best.outcome.serialized = DeepPerSensorEmulator();
  best.outcome.curve = MakeCurve({10, 20}, {4, 2});
  best.outcome.curve.test_rms_pct = {5, 3};
  r.best = {best};
  r.best_seconds = 8;
  ASSERT_TRUE(WriteReproduceReport(r, dir.File("out")).ok());
  const std::vector<std::string> table = absl::StrSplit(
      ReadFile(dir.File("out/table_4_1.csv")), '\n', absl::SkipEmpty());
  ASSERT_EQ(table.size(), 2u);
  EXPECT_THAT(table[1], HasSubstr(",en1,3-2-34,"));
  const std::vector<std::string> best_csv = absl::StrSplit(
      ReadFile(dir.File("out/best.csv")), '\n', absl::SkipEmpty());
  ASSERT_EQ(best_csv.size(), 2u);
  EXPECT_THAT(best_csv[0], ::testing::EndsWith(",bar_rms_pct"));
  EXPECT_THAT(best_csv[1], ::testing::StartsWith("best_en1,job-1,model-1,en1,"
                                                 "4-8-8-1,1234,"));
  EXPECT_EQ(ReadFile(dir.File("out/best_curves.csv")),
            "preset,cycle,train_rms_pct,test_rms_pct\n"
            "best_en1,10,4,5\n"
            "best_en1,20,2,3\n");
  const std::string md = ReadFile(dir.File("out/report.md"));
  EXPECT_THAT(md, HasSubstr("## Best recipes against the bars\n"));
  // 12.5 % against a bar of 1 %: not met.
  EXPECT_THAT(md, HasSubstr("| best_en1 | 4-8-8-1 | 12.5 | <= 1 | no |"));
  EXPECT_THAT(md, HasSubstr("- **best_en1**: 12.5 % (bar 1 %) after 1234 "
                            "cycles in 2 s: bar not met; 75.0 % of its "
                            "squared error sits on readings near a jump"));
}

// ----------------------------------------------------------------- charts

TEST(ReportChartsTest, BandChartSkipsNonPositiveValuesAndEmptySeries) {
  roboemu::testing::TempDir dir;
  BandSeries good{"good", {1, 2, 3}, {2, 1, 0.5}, {1, 0.5, 0.25}, {4, 2, 1}};
  // Nothing drawable: neither a band nor a line.
  BandSeries empty{"empty", {1, 2}, {0, -1}, {0, NAN}, {-1, 0}};
  const std::vector<std::string> elements =
      ChartElements(dir, RenderBandChart({good, empty}, {"t <&>", "x", "y"}));
  EXPECT_THAT(elements, ElementsAre("polygon band good min-max",
                                    "polyline median good median"));
}

TEST(ReportChartsTest, ScatterChartHasOneTitledPointPerDrawablePoint) {
  roboemu::testing::TempDir dir;
  const std::vector<ScatterPoint> points = {
      {1, 10, 0, "a: 10 % in 1 s"},
      {2, 5, 1, "b & c"},
      {3, 0, 1, "zero"},  // not drawable on a log scale
      {-1, 4, 0, "negative"}};
  EXPECT_THAT(ChartElements(dir, RenderScatterChart(points, {"adam seed", "lm"},
                                                    {"title", "x", "y"})),
              ElementsAre("circle point a: 10 % in 1 s", "circle point b & c"));
}

}  // namespace
}  // namespace roboemu::client

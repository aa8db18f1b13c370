// End to end: the real `roboemu reproduce` and `roboemu sweep` binaries
// against the real roboemu-server (one started by the test, or the one the
// command embeds), with the smallest settings, checking the report folders.
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/csv.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/cli_runner.h"
#include "tests/testing/real_server_test.h"
#include "tests/testing/svg_elements.h"
#include "tests/testing/temp_dir.h"

namespace roboemu::client {
namespace {

using ::roboemu::testing::ReadFile;
using ::roboemu::testing::SvgElements;
using ::roboemu::testing::WriteFile;
using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

using ::roboemu::testing::CliResult;

// Lines of a CSV file, each split at commas (no field here is quoted).
std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  for (absl::string_view line :
       absl::StrSplit(ReadFile(path), '\n', absl::SkipEmpty())) {
    rows.push_back(absl::StrSplit(line, ','));
  }
  return rows;
}

double Number(const std::string& field) {
  double v = NAN;
  EXPECT_TRUE(absl::SimpleAtod(field, &v))
      << "not a number: \"" << field << "\"";
  return v;
}

class ReproduceCliTest : public roboemu::testing::RealServerTest {
 protected:
  // Runs `roboemu args`; the server is the test's unless `embedded`, when
  // the command starts its own from ROBOEMU_SERVER_BINARY.
  CliResult Run(const std::string& args, bool embedded = false) {
    std::vector<std::string> argv = roboemu::testing::SplitArgs(args);
    if (embedded) {
      argv.insert(argv.end(), {"--server-binary", ROBOEMU_SERVER_BINARY,
                               "--server-threads", "1"});
    } else {
      argv.insert(argv.end(), {"--server", address_});
    }
    return roboemu::testing::RunCli(argv);
  }
};

const char* const kFigurePresets[] = {"en1v4", "en1v5", "en1v6",
                                      "en1v7", "en1v8", "en1v10"};

TEST_F(ReproduceCliTest, SmallestReproduceWritesTheWholeReport) {
  const std::string out = dir_.File("report");
  const CliResult run = Run(
      absl::StrCat("reproduce --seeds 2 --figure-cycles 20 --table-cycles 50 "
                   "--table-seconds 1 --test-patterns 100 --draws 20 --out ",
                   out));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_THAT(run.out,
              HasSubstr(absl::StrCat("report: ", out, "/report.md\n")));
  for (const char* name :
       {"report.md", "figure_4_1.svg", "figure_4_1.csv", "table_4_1.md",
        "table_4_1.csv", "error_breakdown.csv"}) {
    EXPECT_TRUE(Exists(absl::StrCat(out, "/", name))) << name;
  }
  // No --best: none of its files.
  EXPECT_FALSE(Exists(absl::StrCat(out, "/best.csv")));

  // Figure 4.1: the six presets' median, min, max; one row per report
  // point (every 20 / 10 = 2 cycles), training rms_pct in (0, 200); two
  // seeds, so the median is the mean of min and max.
  std::vector<std::string> header = {"cycle"};
  for (const char* preset : kFigurePresets) {
    for (const char* suffix : {"_median", "_min", "_max"}) {
      header.push_back(absl::StrCat(preset, suffix));
    }
  }
  absl::StatusOr<CsvTable> figure =
      ParseNumericCsv(ReadFile(absl::StrCat(out, "/figure_4_1.csv")), header);
  ASSERT_TRUE(figure.ok()) << figure.status();
  ASSERT_EQ(figure->rows.rows(), 10);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(figure->rows(i, 0), 2 * (i + 1));
    for (int s = 0; s < 6; ++s) {
      SCOPED_TRACE(absl::StrCat("row ", i, " ", kFigurePresets[s]));
      const double median = figure->rows(i, 1 + 3 * s);
      const double lo = figure->rows(i, 2 + 3 * s);
      const double hi = figure->rows(i, 3 + 3 * s);
      EXPECT_GT(lo, 0);
      EXPECT_LT(hi, 200);
      EXPECT_LE(lo, median);
      EXPECT_LE(median, hi);
      EXPECT_NEAR(median, (lo + hi) / 2, 1e-9 * hi);
    }
  }
  // Different seeds give different curves.
  EXPECT_LT(figure->rows(9, 2), figure->rows(9, 3));

  // Table 4.1: the five presets, the seed's figures beside ours.
  const std::vector<std::vector<std::string>> table =
      ReadCsv(absl::StrCat(out, "/table_4_1.csv"));
  ASSERT_EQ(table.size(), 6u);
  EXPECT_THAT(
      table[0],
      ElementsAre("preset", "job_id", "model_id", "emulator", "shape", "cycles",
                  "stop_reason", "wall_seconds", "train_rms_pct",
                  "test_rms_pct", "worst_output", "worst_output_rms_pct",
                  "local_test_rms_pct", "draw10_median", "draw10_p10",
                  "draw10_p90", "seed_test_rms_pct"));
  struct Expected {
    const char *preset, *emulator, *shape;
    double seed;
  };
  const Expected expected[] = {{"en1v10", "en1", "3-40-34", 0.94},
                               {"en2v1", "en2", "3-40-34", 9.68},
                               {"en3v1", "en3", "6-40-34", 14.17},
                               {"en4v1", "en4", "6-40-34", 12.23},
                               {"dyn1v1", "dyn1", "3-20-3", 0.18}};
  for (int k = 0; k < 5; ++k) {
    const std::vector<std::string>& row = table[k + 1];
    SCOPED_TRACE(expected[k].preset);
    ASSERT_EQ(row.size(), 17u);
    EXPECT_EQ(row[0], expected[k].preset);
    EXPECT_THAT(row[1], ::testing::StartsWith("job-"));
    EXPECT_THAT(row[2], ::testing::StartsWith("model-"));
    EXPECT_EQ(row[3], expected[k].emulator);
    EXPECT_EQ(row[4], expected[k].shape);
    const double cycles = Number(row[5]);
    EXPECT_GE(cycles, 1);
    EXPECT_LE(cycles, 50);  // --table-cycles
    EXPECT_THAT(row[6],
                ::testing::AnyOf("max_cycles", "time_limit", "target_reached"));
    for (int c : {7, 8, 9, 11, 12, 13, 14, 15}) {
      const double v = Number(row[c]);
      EXPECT_TRUE(std::isfinite(v)) << table[0][c];
      EXPECT_GE(v, 0) << table[0][c];
    }
    for (int c : {8, 9, 11, 12, 13, 14, 15}) {
      EXPECT_GT(Number(row[c]), 0) << table[0][c];
      EXPECT_LT(Number(row[c]), 200) << table[0][c];
    }
    EXPECT_LE(Number(row[14]), Number(row[13]));  // p10 <= median
    EXPECT_LE(Number(row[13]), Number(row[15]));  // median <= p90
    // The worst output is at least the whole-set figure.
    EXPECT_GE(Number(row[11]), Number(row[9]));
    EXPECT_DOUBLE_EQ(Number(row[16]), expected[k].seed);
  }

  // The error breakdown: 100 fresh patterns of 34 readings (dyn1: 3
  // outputs); the shares of each kind sum to 1.
  const std::vector<std::vector<std::string>> breakdown =
      ReadCsv(absl::StrCat(out, "/error_breakdown.csv"));
  ASSERT_EQ(breakdown.size(), 6u);
  for (int k = 0; k < 5; ++k) {
    const std::vector<std::string>& row = breakdown[k + 1];
    SCOPED_TRACE(expected[k].preset);
    ASSERT_EQ(row.size(), 8u);
    EXPECT_EQ(row[0], expected[k].preset);
    EXPECT_EQ(Number(row[1]), k == 4 ? 300 : 3400);
    EXPECT_NEAR(Number(row[2]) + Number(row[4]) + Number(row[6]), 1, 1e-9);
    EXPECT_NEAR(Number(row[3]) + Number(row[5]) + Number(row[7]), 1, 1e-9);
  }
  // en1 and en2 have no other vehicle: nothing is obstructed.
  EXPECT_EQ(Number(breakdown[1][4]), 0);
  EXPECT_EQ(Number(breakdown[2][4]), 0);

  const std::string md = ReadFile(absl::StrCat(out, "/report.md"));
  EXPECT_THAT(md, HasSubstr("## Figure 4.1\n"));
  EXPECT_THAT(md, HasSubstr("## Table 4.1\n\n| model | shape |"));
  EXPECT_THAT(md, HasSubstr("## The seed's protocol beside ours\n"));
  EXPECT_THAT(md, HasSubstr("test % on 100 patterns (fresh seed) | 10-pattern "
                            "draws: median"));
  EXPECT_THAT(md, HasSubstr("## Where the error sits\n"));
  EXPECT_THAT(md, HasSubstr("The seed's ordering of the refinements"));
  for (const Expected& e : expected) {
    EXPECT_THAT(md, HasSubstr(absl::StrCat("| ", e.preset, " | ", e.shape)));
  }
  // table_4_1.md is the report's Table 4.1 section.
  const std::string table_md = ReadFile(absl::StrCat(out, "/table_4_1.md"));
  EXPECT_THAT(table_md, ::testing::StartsWith("| model | shape |"));
  EXPECT_THAT(md, HasSubstr(absl::StrCat("## Table 4.1\n\n", table_md)));

  std::vector<std::string> series;
  for (const char* preset : kFigurePresets) {
    series.push_back(absl::StrCat("polygon band ", preset, " min-max"));
    series.push_back(absl::StrCat("polyline median ", preset, " median"));
  }
  EXPECT_THAT(SvgElements(dir_, absl::StrCat(out, "/figure_4_1.svg")),
              ElementsAreArray(series));
}

const std::vector<std::string> kSweepHeader = {
    "label",   "job_id",        "emulator",    "encoding",   "layers",
    "hidden",  "patterns",      "algorithm",   "parameters", "cycles",
    "seconds", "train_rms_pct", "test_rms_pct"};

// A 2 x 1 grid: two hidden sizes, one composed encoding; a time budget the
// 20 cycles never reach, even on a loaded machine. Per-sensor with
// cos/sin headings: 4 network inputs (sensor position and beam direction),
// one output; (4 + 1) h + (h + 1) weights.
void CheckSweep(const roboemu::testing::TempDir& dir, const std::string& out,
                const CliResult& run) {
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_THAT(run.out, HasSubstr(absl::StrCat("sweep: ", out, "/sweep.md\n")));
  const std::vector<std::vector<std::string>> csv =
      ReadCsv(absl::StrCat(out, "/sweep.csv"));
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv[0], kSweepHeader);
  const int hidden[] = {4, 8};
  for (int k = 0; k < 2; ++k) {
    const std::vector<std::string>& row = csv[k + 1];
    SCOPED_TRACE(k);
    ASSERT_EQ(row.size(), kSweepHeader.size());
    EXPECT_EQ(row[0], absl::StrCat("en1 h", hidden[k], " per_sensor+cos_sin"));
    EXPECT_THAT(row[1], ::testing::StartsWith("job-"));
    EXPECT_EQ(row[2], "en1");
    EXPECT_EQ(row[3], "per_sensor+cos_sin");
    EXPECT_EQ(row[4], "1");
    EXPECT_EQ(row[5], absl::StrCat(hidden[k]));
    EXPECT_EQ(row[6], "400");  // no preset, no --patterns: the engine's P
    EXPECT_EQ(row[8], absl::StrCat(5 * hidden[k] + hidden[k] + 1));
    EXPECT_EQ(row[9], "20");  // --max-cycles
    const double seconds = Number(row[10]);
    EXPECT_GE(seconds, 0);
    EXPECT_LT(seconds, 30);
    for (int c : {11, 12}) {
      EXPECT_GT(Number(row[c]), 0) << kSweepHeader[c];
      EXPECT_LT(Number(row[c]), 200) << kSweepHeader[c];
    }
  }
  const std::string md = ReadFile(absl::StrCat(out, "/sweep.md"));
  EXPECT_THAT(md, HasSubstr("| en1 | per_sensor+cos_sin | 1 | 4 | 400 |"));
  EXPECT_THAT(md, HasSubstr("| en1 | per_sensor+cos_sin | 1 | 8 | 400 |"));
  const std::vector<std::string> points =
      SvgElements(dir, absl::StrCat(out, "/sweep.svg"));
  ASSERT_EQ(points.size(), 2u) << ::testing::PrintToString(points);
  EXPECT_THAT(points[0], ::testing::StartsWith(
                             "circle point en1 h4 per_sensor+cos_sin: "));
  EXPECT_THAT(points[1], ::testing::StartsWith(
                             "circle point en1 h8 per_sensor+cos_sin: "));
}

// The smallest controller comparison: both tasks, every row, the table.
TEST_F(ReproduceCliTest, TinyControllerComparisonWritesItsTable) {
  const std::string out = dir_.File("controllers");
  const CliResult run = Run(absl::StrCat(
      "reproduce --controllers --best-seconds 0.3 --controller-seconds 0.5 "
      "--controller-scenes 8 --out ",
      out));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_THAT(run.out,
              HasSubstr(absl::StrCat("report: ", out, "/controllers.md\n")));
  std::ifstream in(out + "/controllers.md");
  const std::string table((std::istreambuf_iterator<char>(in)),
                          std::istreambuf_iterator<char>());
  EXPECT_THAT(table, HasSubstr("same 8 fresh start scenes"));
  for (const char* row :
       {"| follow_wall | best_en1 + best_dyn1 |",
        "| follow_wall | en1v10 + best_dyn1 (weaker) |",
        "| follow_wall | analytical | - |", "| follow_wall | rule baseline |",
        "| pass | best_en3 + best_dyn1 |", "| pass | analytical |",
        "| pass | rule baseline | - | - |"}) {
    EXPECT_THAT(table, HasSubstr(row));
  }
}

TEST_F(ReproduceCliTest, TinySweepAgainstARunningServer) {
  const std::string out = dir_.File("sweep");
  CheckSweep(dir_, out,
             Run(absl::StrCat("sweep --emulator en1 --hidden 4,8 --encodings "
                              "cos_sin+per_sensor --max-seconds 25 "
                              "--max-cycles 20 --test-patterns 100 --out ",
                              out)));
}

TEST_F(ReproduceCliTest, TinySweepOnAnEmbeddedServer) {
  const std::string out = dir_.File("sweep-embedded");
  CheckSweep(dir_, out,
             Run(absl::StrCat("sweep --emulator en1 --hidden 4,8 --encodings "
                              "cos_sin+per_sensor --max-seconds 25 "
                              "--max-cycles 20 --test-patterns 100 --out ",
                              out),
                 /*embedded=*/true));
}

// Into a pipe, a thousand cycles give a progress line for the first, at
// most one a second after it, and one for the last.
TEST_F(ReproduceCliTest, SweepPrintsAtMostAProgressLineASecond) {
  const std::string out = dir_.File("sweep-progress");
  const CliResult run = Run(absl::StrCat(
      "sweep --emulator en1 --hidden 4 --patterns 50 --test-patterns 50 "
      "--max-cycles 1000 --max-seconds 60 --out ",
      out));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const std::vector<std::vector<std::string>> csv =
      ReadCsv(absl::StrCat(out, "/sweep.csv"));
  ASSERT_EQ(csv.size(), 2u);
  EXPECT_EQ(csv[1][9], "1000");  // cycles
  const double seconds = Number(csv[1][10]);
  int lines = 0;
  for (absl::string_view line : absl::StrSplit(run.out, '\n')) {
    lines += absl::StartsWith(line, "[en1 h4 p50] cycle ");
  }
  EXPECT_GE(lines, 2);
  EXPECT_LE(lines, 2 + std::ceil(seconds)) << run.out;
  EXPECT_THAT(run.out, HasSubstr("[en1 h4 p50] cycle 1000 "));
}

TEST_F(ReproduceCliTest, BadEncodingIsAUsageError) {
  const CliResult run = Run(absl::StrCat(
      "sweep --emulator en1 --encodings seed,per_sensor+per_sensor "
      "--out ",
      dir_.File("never")));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("--encodings: repeated token \"per_sensor\""));
  EXPECT_FALSE(Exists(dir_.File("never/sweep.csv")));
}

}  // namespace
}  // namespace roboemu::client

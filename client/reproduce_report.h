// The report folder of `roboemu reproduce`: report.md (headline table
// first, then Figure 4.1, Table 4.1, the seed's protocol, the error
// breakdown, the best recipes and a plain-words section generated from the
// numbers), figure_4_1.svg/.csv, table_4_1.md/.csv, error_breakdown.csv and
// with --best best.csv, best_curves.svg/.csv.
#ifndef ROBOEMU_CLIENT_REPRODUCE_REPORT_H_
#define ROBOEMU_CLIENT_REPRODUCE_REPORT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/job_runner.h"
#include "client/local_evaluation.h"

namespace roboemu::client {

// One Figure 4.1 preset over its seeds.
struct FigureSeries {
  std::string preset;
  std::vector<JobOutcome> runs;  // one per seed
};

// One trained model of Table 4.1 or of --best, with its local evaluation.
struct EvaluatedModel {
  std::string preset;
  std::string emulator;  // "en1", ...
  JobOutcome outcome;
  LocalEvaluation local;
  // Table 4.1: the seed's test rms_pct (10 patterns) and cycle count;
  // --best: the bar (seed_cycles unused).
  double reference_rms_pct = 0;
  int64_t seed_cycles = 0;
};

struct ReproduceReport {
  bool quick = false;
  int seeds = 0;
  int64_t figure_cycles = 0;
  double table_seconds = 0;
  double best_seconds = 0;
  int test_patterns = 0;
  int draws = 0;
  std::vector<FigureSeries> figure;
  std::vector<EvaluatedModel> table;
  std::vector<EvaluatedModel> best;  // empty without --best
  double total_seconds = 0;
};

// Figure 4.1 as numbers: one row per cycle every series reached, columns
// "cycle" then "<preset>_median", "<preset>_min", "<preset>_max" of the
// training rms_pct over seeds.
struct FigureTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};
FigureTable BuildFigureTable(const std::vector<FigureSeries>& figure);

// Writes every file into `dir` (created if missing). Internal /
// PermissionDenied style errors name the file.
absl::Status WriteReproduceReport(const ReproduceReport& report,
                                  const std::string& dir);

// The seed's Table 4.1 (docs/model.md §9): test rms_pct on 10 patterns.
struct SeedResult {
  const char* preset;
  const char* emulator;
  double test_rms_pct;
  int64_t cycles;
};
const std::vector<SeedResult>& SeedTable41();

// The bars for the best recipes: preset, emulator, test rms_pct.
const std::vector<SeedResult>& BestBars();

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_REPRODUCE_REPORT_H_

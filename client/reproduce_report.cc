#include "client/reproduce_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "api/names.h"
#include "client/csv.h"
#include "client/curve_chart.h"
#include "client/report_charts.h"
#include "core/emulator/error_breakdown.h"
#include "core/emulator/trained_emulator.h"

namespace roboemu::client {
namespace {

std::string Num(double v) {
  return std::isfinite(v) ? absl::StrFormat("%.3g", v) : "-";
}
std::string Share(double v) {
  return std::isfinite(v) ? absl::StrFormat("%.1f", 100 * v) : "-";
}

// The network's shape, inputs-hidden[-hidden...]-outputs. From the exported
// text when there is one: the server's model metadata leaves hidden_layers
// and network_inputs / network_outputs unset, so a per-sensor or deep
// network would read as a one-layer whole-vehicle one.
std::string Shape(const JobOutcome& outcome) {
  if (!outcome.serialized.empty()) {
    absl::StatusOr<std::shared_ptr<const TrainedEmulator>> emulator =
        TrainedEmulator::Parse(outcome.serialized);
    if (emulator.ok()) {
      const NetworkWeights& n = (*emulator)->network();
      std::string shape = absl::StrCat(n.num_inputs);
      for (int l = 0; l < std::max(1, n.hidden_layers); ++l) {
        absl::StrAppend(&shape, "-", n.hidden_units);
      }
      return absl::StrCat(shape, "-", n.num_outputs);
    }
  }
  const v1::Model& m = outcome.model;
  return absl::StrCat(m.num_inputs(), "-", m.hidden_units(), "-",
                      m.num_outputs());
}

// The output with the largest test rms_pct: (name, value).
std::pair<std::string, double> WorstOutput(const v1::Model& m) {
  std::pair<std::string, double> worst{"-", NAN};
  for (int i = 0; i < m.test_rms_pct_per_output_size(); ++i) {
    const double v = m.test_rms_pct_per_output(i);
    if (!(v <= worst.second)) {
      worst = {i < m.output_names_size() ? m.output_names(i) : absl::StrCat(i),
               v};
    }
  }
  return worst;
}

// CSV field: quoted when it holds a comma or a quote.
std::string Field(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

absl::Status WriteFile(const std::string& dir, const std::string& name,
                       const std::string& text) {
  const std::string path = absl::StrCat(dir, "/", name);
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) {
    return absl::PermissionDeniedError(absl::StrCat("cannot write ", path));
  }
  return absl::OkStatus();
}

const EvaluatedModel* FindByEmulator(const std::vector<EvaluatedModel>& models,
                                     const std::string& emulator) {
  for (const EvaluatedModel& m : models) {
    if (m.emulator == emulator) return &m;
  }
  return nullptr;
}

std::string ModeLine(const ReproduceReport& r) {
  return absl::StrFormat(
      "Figure 4.1: %d seed(s), %d cycles. Table 4.1: the presets' cycle counts "
      "or target, at most %g s per job. Test sets: %d fresh patterns; seed "
      "protocol: %d draws of 10 patterns.%s Total wall time %.0f s.",
      r.seeds, r.figure_cycles, r.table_seconds, r.test_patterns, r.draws,
      r.best.empty() ? ""
                     : absl::StrFormat(" Best recipes: at most %g s per job.",
                                       r.best_seconds),
      r.total_seconds);
}

std::string HeadlineTable(const ReproduceReport& r) {
  std::string md = absl::StrFormat(
      "| emulator | seed, Table 4.1 (10 patterns) | seed's recipe here (%d "
      "patterns) | same, median of 10-pattern draws |",
      r.test_patterns);
  std::string rule = "|---|---|---|---|";
  if (!r.best.empty()) {
    absl::StrAppend(&md, absl::StrFormat(" best recipe (%d patterns) | bar |",
                                         r.test_patterns));
    absl::StrAppend(&rule, "---|---|");
  }
  absl::StrAppend(&md, "\n", rule, "\n");
  for (const SeedResult& seed : SeedTable41()) {
    const EvaluatedModel* ours = FindByEmulator(r.table, seed.emulator);
    absl::StrAppend(
        &md, "| ", seed.emulator, " | ", Num(seed.test_rms_pct), " | ",
        ours != nullptr ? Num(ours->outcome.job.test_rms_pct()) : "-", " | ",
        ours != nullptr ? Num(ours->local.draw_median) : "-", " |");
    if (!r.best.empty()) {
      const EvaluatedModel* best = FindByEmulator(r.best, seed.emulator);
      absl::StrAppend(
          &md, " ",
          best != nullptr ? Num(best->outcome.job.test_rms_pct()) : "-", " | ",
          best != nullptr ? absl::StrCat("<= ", Num(best->reference_rms_pct))
                          : "-",
          " |");
    }
    absl::StrAppend(&md, "\n");
  }
  return md;
}

std::string Table41Markdown(const ReproduceReport& r) {
  std::string md = absl::StrFormat(
      "| model | shape | seed test %% (10 patterns) | seed cycles | cycles | "
      "stop | wall s | train %% | test %% (%d patterns) | worst output %% |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n",
      r.test_patterns);
  for (const EvaluatedModel& m : r.table) {
    const v1::Job& job = m.outcome.job;
    const auto [worst_name, worst] = WorstOutput(m.outcome.model);
    absl::StrAppend(
        &md,
        absl::StrFormat("| %s | %s | %s | %d | %d | %s | %.1f | %s | %s | %s "
                        "(%s) |\n",
                        m.preset, Shape(m.outcome), Num(m.reference_rms_pct),
                        m.seed_cycles, job.cycles(),
                        api::StopReasonName(job.stop_reason()),
                        job.elapsed_seconds(), Num(job.train_rms_pct()),
                        Num(job.test_rms_pct()), Num(worst), worst_name));
  }
  return md;
}

std::string ModelsCsv(const std::vector<EvaluatedModel>& models,
                      const char* reference_name) {
  std::string csv = absl::StrCat(
      "preset,job_id,model_id,emulator,shape,cycles,stop_reason,wall_seconds,"
      "train_rms_pct,test_rms_pct,worst_output,worst_output_rms_pct,"
      "local_test_rms_pct,draw10_median,draw10_p10,draw10_p90,",
      reference_name, "\n");
  for (const EvaluatedModel& m : models) {
    const v1::Job& job = m.outcome.job;
    const auto [worst_name, worst] = WorstOutput(m.outcome.model);
    absl::StrAppend(
        &csv,
        absl::StrJoin(
            {Field(m.preset), Field(job.id()), Field(job.model_id()),
             Field(m.emulator), Shape(m.outcome), absl::StrCat(job.cycles()),
             api::StopReasonName(job.stop_reason()),
             FormatNumber(job.elapsed_seconds()),
             FormatNumber(job.train_rms_pct()),
             FormatNumber(job.test_rms_pct()), Field(worst_name),
             FormatNumber(worst), FormatNumber(m.local.test_rms_pct),
             FormatNumber(m.local.draw_median), FormatNumber(m.local.draw_p10),
             FormatNumber(m.local.draw_p90), FormatNumber(m.reference_rms_pct)},
            ","),
        "\n");
  }
  return csv;
}

std::string ProtocolMarkdown(const ReproduceReport& r,
                             const std::vector<EvaluatedModel>& models) {
  std::string md = absl::StrFormat(
      "| model | test %% on %d patterns (fresh seed) | 10-pattern draws: "
      "median | 10th pct | 90th pct | median / %d-pattern |\n"
      "|---|---|---|---|---|---|\n",
      r.test_patterns, r.test_patterns);
  for (const EvaluatedModel& m : models) {
    absl::StrAppend(
        &md,
        absl::StrFormat("| %s | %s | %s | %s | %s | %s |\n", m.preset,
                        Num(m.local.test_rms_pct), Num(m.local.draw_median),
                        Num(m.local.draw_p10), Num(m.local.draw_p90),
                        Num(m.local.draw_median / m.local.test_rms_pct)));
  }
  return md;
}

std::string BreakdownMarkdown(const std::vector<EvaluatedModel>& models) {
  std::string md =
      "| model | near a jump: % of readings | % of squared error | "
      "obstructed: % of readings | % of squared error | rest: % of readings "
      "| % of squared error |\n|---|---|---|---|---|---|---|\n";
  for (const EvaluatedModel& m : models) {
    const ErrorBreakdown& b = m.local.breakdown;
    absl::StrAppend(&md, "| ", m.preset);
    for (int c = 0; c < kNumReadingClasses; ++c) {
      absl::StrAppend(&md, " | ", Share(b.reading_share[c]), " | ",
                      Share(b.error_share[c]));
    }
    absl::StrAppend(&md, " |\n");
  }
  return md;
}

std::string BreakdownCsv(const std::vector<EvaluatedModel>& models) {
  std::string csv =
      "preset,readings,near_jump_readings,near_jump_error,obstructed_readings,"
      "obstructed_error,rest_readings,rest_error\n";
  for (const EvaluatedModel& m : models) {
    const ErrorBreakdown& b = m.local.breakdown;
    absl::StrAppend(&csv, Field(m.preset), ",", b.readings);
    for (int c = 0; c < kNumReadingClasses; ++c) {
      absl::StrAppend(&csv, ",", FormatNumber(b.reading_share[c]), ",",
                      FormatNumber(b.error_share[c]));
    }
    absl::StrAppend(&csv, "\n");
  }
  return csv;
}

// Final median training rms_pct of each Figure 4.1 series.
std::vector<std::pair<std::string, double>> FinalMedians(
    const FigureTable& table) {
  std::vector<std::pair<std::string, double>> finals;
  if (table.rows.empty()) return finals;
  for (size_t c = 1; c + 2 < table.header.size(); c += 3) {
    std::string name = table.header[c];
    name.resize(name.size() - std::string("_median").size());
    finals.push_back({name, table.rows.back()[c]});
  }
  return finals;
}

std::string PlainWords(const ReproduceReport& r, const FigureTable& figure) {
  std::string md;
  if (r.quick) {
    absl::StrAppend(&md,
                    "- **Quick mode**: fewer seeds, cycles and test patterns "
                    "and short time budgets; a first look, not the result.\n");
  }
  absl::StrAppend(
      &md,
      absl::StrFormat(
          "- **How we measure.** rms_pct as docs/model.md §7 reads it "
          "strictly: the "
          "scaled error as a percentage of a modulus range of width 1 (the "
          "lenient reading, the full [-1, 1] range, would halve every "
          "figure), on %d fresh patterns drawn uniformly over the model's "
          "whole domain, which includes poses overlapping the wall and the "
          "other vehicle (negative readings, jumps). The seed reported 10 "
          "test patterns.\n",
          r.test_patterns));
  for (const EvaluatedModel& m : r.table) {
    const double ours = m.outcome.job.test_rms_pct();
    absl::StrAppend(
        &md,
        absl::StrFormat(
            "- **%s**: %s %% on %d patterns against the seed's %s %% (%sx). "
            "Drawn 10 at a time, it reads %s %% at the median, %s to %s %% "
            "between the 10th and 90th percentiles: a 10-pattern draw reads "
            "%sx the large-set figure at the median and %sx at the 10th "
            "percentile.\n",
            m.preset, Num(ours), r.test_patterns, Num(m.reference_rms_pct),
            Num(ours / m.reference_rms_pct), Num(m.local.draw_median),
            Num(m.local.draw_p10), Num(m.local.draw_p90),
            Num(m.local.draw_median / m.local.test_rms_pct),
            Num(m.local.draw_p10 / m.local.test_rms_pct)));
  }
  for (const EvaluatedModel& m : r.table) {
    const ErrorBreakdown& b = m.local.breakdown;
    const int jump = static_cast<int>(ReadingClass::kNearJump);
    const int obstructed = static_cast<int>(ReadingClass::kObstructed);
    absl::StrAppend(
        &md, absl::StrFormat(
                 "- **Where %s's error sits**: %s are %s %% of its "
                 "readings and carry %s %% of the squared error",
                 m.preset,
                 m.emulator == "dyn1" ? "patterns with an angle in (0, 0.01)"
                                      : "readings near a jump",
                 Share(b.reading_share[jump]), Share(b.error_share[jump])));
    if (b.reading_share[obstructed] > 0) {
      absl::StrAppend(
          &md, absl::StrFormat("; readings the other vehicle occludes or "
                               "contains are %s %% and carry %s %%",
                               Share(b.reading_share[obstructed]),
                               Share(b.error_share[obstructed])));
    }
    absl::StrAppend(&md, ".\n");
  }
  const auto finals = FinalMedians(figure);
  if (finals.size() >= 2) {
    std::vector<std::string> inversions, values;
    for (size_t i = 0; i < finals.size(); ++i) {
      values.push_back(
          absl::StrCat(finals[i].first, " ", Num(finals[i].second)));
      if (i > 0 && !(finals[i].second < finals[i - 1].second)) {
        inversions.push_back(absl::StrCat(
            finals[i].first,
            finals[i].second == finals[i - 1].second ? " ties "
                                                     : " ends above ",
            finals[i - 1].first));
      }
    }
    absl::StrAppend(
        &md,
        absl::StrFormat(
            "- **The seed's ordering of the refinements** (each of en1v4 ... "
            "en1v10 ends lower than the one before) %s here after %d cycles "
            "(median final training rms_pct over %d seed(s): %s)%s.\n",
            inversions.empty() ? "holds" : "does not hold", r.figure_cycles,
            r.seeds, absl::StrJoin(values, ", "),
            inversions.empty()
                ? ""
                : absl::StrCat("; ", absl::StrJoin(inversions, "; "))));
  }
  for (const EvaluatedModel& m : r.best) {
    const double got = m.outcome.job.test_rms_pct();
    const bool met = got <= m.reference_rms_pct;
    absl::StrAppend(
        &md,
        absl::StrFormat(
            "- **%s**: %s %% (bar %s %%) after %d cycles in %.0f s: %s.\n",
            m.preset, Num(got), Num(m.reference_rms_pct),
            m.outcome.job.cycles(), m.outcome.job.elapsed_seconds(),
            met ? "bar met"
                : absl::StrFormat(
                      "bar not met; %s %% of its squared error sits %s, where "
                      "a smooth network cannot follow the model's "
                      "discontinuities",
                      Share(m.local.breakdown.error_share[static_cast<int>(
                          ReadingClass::kNearJump)]),
                      m.emulator == "dyn1" ? "at angles in (0, 0.01)"
                                           : "on readings near a jump")));
  }
  return md;
}

std::string BestMarkdown(const ReproduceReport& r) {
  std::string md = absl::StrFormat(
      "| preset | shape | test %% (%d patterns) | bar | met | train %% | "
      "cycles | stop | wall s | 10-pattern median |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n",
      r.test_patterns);
  for (const EvaluatedModel& m : r.best) {
    const v1::Job& job = m.outcome.job;
    absl::StrAppend(
        &md, absl::StrFormat(
                 "| %s | %s | %s | <= %s | %s | %s | %d | %s | "
                 "%.1f | %s |\n",
                 m.preset, Shape(m.outcome), Num(job.test_rms_pct()),
                 Num(m.reference_rms_pct),
                 job.test_rms_pct() <= m.reference_rms_pct ? "yes" : "no",
                 Num(job.train_rms_pct()), job.cycles(),
                 api::StopReasonName(job.stop_reason()), job.elapsed_seconds(),
                 Num(m.local.draw_median)));
  }
  return md;
}

std::string CurvesCsv(const std::vector<EvaluatedModel>& models) {
  std::string csv = "preset,cycle,train_rms_pct,test_rms_pct\n";
  for (const EvaluatedModel& m : models) {
    const Curve& c = m.outcome.curve;
    for (size_t i = 0; i < c.cycle.size(); ++i) {
      absl::StrAppend(&csv, Field(m.preset), ",", FormatNumber(c.cycle[i]), ",",
                      FormatNumber(c.train_rms_pct[i]), ",",
                      FormatNumber(c.test_rms_pct[i]), "\n");
    }
  }
  return csv;
}

}  // namespace

const std::vector<SeedResult>& SeedTable41() {
  static const auto* table =
      new std::vector<SeedResult>{{"en1v10", "en1", 0.94, 22661},
                                  {"en2v1", "en2", 9.68, 65366},
                                  {"en3v1", "en3", 14.17, 63242},
                                  {"en4v1", "en4", 12.23, 54801},
                                  {"dyn1v1", "dyn1", 0.18, 118088}};
  return *table;
}

const std::vector<SeedResult>& BestBars() {
  static const auto* bars =
      new std::vector<SeedResult>{{"best_en1", "en1", 1, 0},
                                  {"best_en2", "en2", 3, 0},
                                  {"best_en3", "en3", 6, 0},
                                  {"best_en4", "en4", 6, 0},
                                  {"best_dyn1", "dyn1", 0.2, 0}};
  return *bars;
}

FigureTable BuildFigureTable(const std::vector<FigureSeries>& figure) {
  FigureTable table;
  table.header = {"cycle"};
  // The cycles every run of every series reported.
  std::set<double> common;
  bool first = true;
  for (const FigureSeries& series : figure) {
    for (const JobOutcome& run : series.runs) {
      std::set<double> cycles(run.curve.cycle.begin(), run.curve.cycle.end());
      if (first) {
        common = cycles;
        first = false;
      } else {
        std::set<double> both;
        std::set_intersection(common.begin(), common.end(), cycles.begin(),
                              cycles.end(), std::inserter(both, both.begin()));
        common = both;
      }
    }
  }
  for (const FigureSeries& series : figure) {
    for (const char* suffix : {"_median", "_min", "_max"}) {
      table.header.push_back(series.preset + suffix);
    }
  }
  for (double cycle : common) {
    std::vector<double> row = {cycle};
    for (const FigureSeries& series : figure) {
      std::vector<double> values;
      for (const JobOutcome& run : series.runs) {
        const auto it =
            std::find(run.curve.cycle.begin(), run.curve.cycle.end(), cycle);
        values.push_back(run.curve.train_rms_pct[it - run.curve.cycle.begin()]);
      }
      row.push_back(Quantile(values, 0.5));
      row.push_back(*std::min_element(values.begin(), values.end()));
      row.push_back(*std::max_element(values.begin(), values.end()));
    }
    table.rows.push_back(row);
  }
  return table;
}

absl::Status WriteReproduceReport(const ReproduceReport& r,
                                  const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    return absl::PermissionDeniedError(
        absl::StrCat("--out: cannot create ", dir, ": ", error.message()));
  }
  const FigureTable figure = BuildFigureTable(r.figure);
  MatrixXd figure_rows(figure.rows.size(), figure.header.size());
  for (size_t i = 0; i < figure.rows.size(); ++i) {
    for (size_t j = 0; j < figure.header.size(); ++j) {
      figure_rows(i, j) = figure.rows[i][j];
    }
  }
  absl::Status status = WriteFile(dir, "figure_4_1.csv",
                                  FormatNumericCsv(figure.header, figure_rows));
  if (!status.ok()) return status;
  std::vector<BandSeries> bands;
  for (size_t s = 0; s < r.figure.size(); ++s) {
    BandSeries band;
    band.label = r.figure[s].preset;
    for (const std::vector<double>& row : figure.rows) {
      band.x.push_back(row[0]);
      band.median.push_back(row[1 + 3 * s]);
      band.lo.push_back(row[2 + 3 * s]);
      band.hi.push_back(row[3 + 3 * s]);
    }
    bands.push_back(band);
  }
  status = WriteFile(
      dir, "figure_4_1.svg",
      RenderBandChart(bands,
                      {absl::StrFormat("Figure 4.1: training rms_pct, median "
                                       "and min-max over %d seed(s)%s",
                                       r.seeds, r.quick ? " (quick)" : ""),
                       "cycle", "rms_pct (log scale)"}));
  if (!status.ok()) return status;

  const std::string table41 = Table41Markdown(r);
  status = WriteFile(dir, "table_4_1.md", table41);
  if (!status.ok()) return status;
  status =
      WriteFile(dir, "table_4_1.csv", ModelsCsv(r.table, "seed_test_rms_pct"));
  if (!status.ok()) return status;
  std::vector<EvaluatedModel> all = r.table;
  all.insert(all.end(), r.best.begin(), r.best.end());
  status = WriteFile(dir, "error_breakdown.csv", BreakdownCsv(all));
  if (!status.ok()) return status;

  std::string md = absl::StrCat(
      "# roboemu: the seed's Figure 4.1 and Table 4.1 through the server",
      r.quick ? " (QUICK MODE: a first look)" : "", "\n\n", HeadlineTable(r),
      "\n", ModeLine(r),
      " Regenerate with `scripts/reproduce.sh` (which runs `roboemu reproduce "
      "--best --out docs/results`, then `roboemu reproduce --controllers` for "
      "the controllers of docs/model.md §10: "
      "[controllers.md](controllers.md)).\n\n");
  absl::StrAppend(&md, "## In plain words\n\n", PlainWords(r, figure), "\n");
  absl::StrAppend(&md, "## Figure 4.1\n\n![Figure 4.1](figure_4_1.svg)\n\n",
                  "Training rms_pct of en1v4 ... en1v10 (no target: every run "
                  "goes the full length). Numbers: [figure_4_1.csv]"
                  "(figure_4_1.csv).\n\n");
  const auto finals = FinalMedians(figure);
  if (!finals.empty()) {
    absl::StrAppend(
        &md, "| preset | final median | min | max |\n|---|---|---|---|\n");
    for (size_t s = 0; s < finals.size(); ++s) {
      absl::StrAppend(&md, "| ", finals[s].first, " | ",
                      Num(figure.rows.back()[1 + 3 * s]), " | ",
                      Num(figure.rows.back()[2 + 3 * s]), " | ",
                      Num(figure.rows.back()[3 + 3 * s]), " |\n");
    }
    absl::StrAppend(&md, "\n");
  }
  absl::StrAppend(&md, "## Table 4.1\n\n", table41,
                  "\nTrain and test as the server reports them (GetJob); "
                  "worst output: the largest per-output test rms_pct. Also in "
                  "[table_4_1.md](table_4_1.md) and "
                  "[table_4_1.csv](table_4_1.csv).\n\n");
  absl::StrAppend(&md, "## The seed's protocol beside ours\n\n",
                  ProtocolMarkdown(r, all),
                  "\nEvaluated on the client: the exported model, fresh "
                  "patterns from a seed the training never used.\n\n");
  absl::StrAppend(
      &md, "## Where the error sits\n\n", BreakdownMarkdown(all),
      absl::StrFormat("\nNear a jump: the scaled reading changes by more than "
                      "%g when one input moves by %g %% of its range (dyn1: "
                      "angle in (0, %g)). Obstructed: the reading differs from "
                      "the same scene without the other vehicle. Each reading "
                      "counts in the first class that applies. Numbers: "
                      "[error_breakdown.csv](error_breakdown.csv).\n\n",
                      kJumpThreshold, 100 * kJumpStep, kSmallAngle));
  if (!r.best.empty()) {
    absl::StrAppend(&md, "## Best recipes against the bars\n\n",
                    BestMarkdown(r),
                    "\n![best curves](best_curves.svg)\n\nCurves: "
                    "[best_curves.csv](best_curves.csv); table: "
                    "[best.csv](best.csv).\n\n");
    status = WriteFile(dir, "best.csv", ModelsCsv(r.best, "bar_rms_pct"));
    if (!status.ok()) return status;
    status = WriteFile(dir, "best_curves.csv", CurvesCsv(r.best));
    if (!status.ok()) return status;
    std::vector<Curve> curves;
    for (const EvaluatedModel& m : r.best) curves.push_back(m.outcome.curve);
    PlotOptions plot;
    plot.title = absl::StrCat("best recipes: rms_pct vs cycle",
                              r.quick ? " (quick)" : "");
    status = WriteFile(dir, "best_curves.svg", RenderCurvesSvg(curves, plot));
    if (!status.ok()) return status;
  }
  return WriteFile(dir, "report.md", md);
}

}  // namespace roboemu::client

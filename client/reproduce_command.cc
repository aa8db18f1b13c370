#include "client/reproduce_command.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "client/command_error.h"
#include "client/file_io.h"
#include "client/job_runner.h"
#include "client/local_evaluation.h"
#include "client/reproduce_controllers.h"
#include "client/reproduce_report.h"
#include "core/emulator/presets.h"

namespace roboemu::client {
namespace {

// Figure 4.1's series (docs/model.md §9; en1v9 is not a preset: docs/model.md
// §8).
const std::vector<std::string>& FigurePresets() {
  static const auto* presets = new std::vector<std::string>{
      "en1v4", "en1v5", "en1v6", "en1v7", "en1v8", "en1v10"};
  return *presets;
}

// Report points per long job: enough for a curve, few enough to stream.
constexpr int64_t kPointsPerCurve = 100;

// The fresh test patterns' seed differs from every job's (jobs use
// options.seed + small offsets).
constexpr uint64_t kLocalSeedOffset = 0x5eed0000;

v1::StartJobRequest PresetRequest(const std::string& preset, uint64_t seed,
                                  const std::string& name) {
  v1::StartJobRequest request;
  request.set_preset(preset);
  request.set_display_name(name);
  request.mutable_options()->set_seed(seed);
  return request;
}

int64_t PresetMaxCycles(const std::string& preset) {
  absl::StatusOr<Preset> p = FindPreset(preset);
  return p.ok() ? p->options.max_cycles : 10000;
}

std::vector<JobSpec> FigureJobs(const ReproduceOptions& o) {
  std::vector<JobSpec> jobs;
  for (const std::string& preset : FigurePresets()) {
    for (int s = 0; s < o.seeds; ++s) {
      const std::string label = absl::StrCat(preset, " seed ", o.seed + s);
      v1::StartJobRequest request =
          PresetRequest(preset, o.seed + s, "reproduce " + label);
      v1::TrainingOptions* options = request.mutable_options();
      options->set_max_cycles(o.figure_cycles);
      options->set_report_every(
          static_cast<int32_t>(std::max<int64_t>(1, o.figure_cycles / 10)));
      // Every run the full length, as in the seed's figure.
      options->set_target_rms_pct(0);
      jobs.push_back({label, request});
    }
  }
  return jobs;
}

// Table 4.1 or --best jobs: one per preset, a time budget each.
std::vector<JobSpec> ModelJobs(const ReproduceOptions& o,
                               const std::vector<SeedResult>& presets,
                               int64_t max_cycles, double seconds,
                               bool test_curve) {
  std::vector<JobSpec> jobs;
  for (const SeedResult& row : presets) {
    v1::StartJobRequest request = PresetRequest(
        row.preset, o.seed, absl::StrCat("reproduce ", row.preset));
    v1::TrainingOptions* options = request.mutable_options();
    const int64_t cycles =
        max_cycles > 0 ? max_cycles : PresetMaxCycles(row.preset);
    if (max_cycles > 0) options->set_max_cycles(max_cycles);
    options->set_max_seconds(seconds);
    options->set_test_patterns(o.test_patterns);
    if (test_curve) {
      // The best recipes end on their time budgets, at cycle counts nobody
      // knows beforehand: their presets' report_every gives the curve.
      options->set_evaluate_test_at_reports(true);
    } else {
      options->set_report_every(
          static_cast<int32_t>(std::max<int64_t>(1, cycles / kPointsPerCurve)));
    }
    jobs.push_back({row.preset, request});
  }
  return jobs;
}

absl::StatusOr<std::vector<EvaluatedModel>> Evaluate(
    const ReproduceOptions& o, const std::vector<SeedResult>& presets,
    std::vector<JobOutcome> outcomes, std::ostream& progress) {
  std::vector<EvaluatedModel> models;
  for (size_t i = 0; i < outcomes.size(); ++i) {
    EvaluatedModel m;
    m.preset = presets[i].preset;
    m.emulator = presets[i].emulator;
    m.reference_rms_pct = presets[i].test_rms_pct;
    m.seed_cycles = presets[i].cycles;
    m.outcome = std::move(outcomes[i]);
    if (m.outcome.serialized.empty()) {
      return absl::InternalError(absl::StrCat(
          "job ", m.outcome.job.id(), " (", m.preset, ") published no model"));
    }
    LocalEvaluationOptions local;
    local.test_patterns = o.test_patterns;
    local.draws = o.draws;
    local.seed = kLocalSeedOffset + o.seed + i;
    absl::StatusOr<LocalEvaluation> evaluation =
        EvaluateLocally(m.outcome.serialized, local);
    if (!evaluation.ok()) return evaluation.status();
    m.local = *evaluation;
    progress << "[" << m.preset << "] local test " << m.local.test_rms_pct
             << "%, 10-pattern median " << m.local.draw_median << "%\n"
             << std::flush;
    models.push_back(std::move(m));
  }
  return models;
}

// `reproduce --controllers`: the comparison to <out>/controllers.md.
int ReportControllers(const ReproduceOptions& o, JobRunner& runner,
                      std::ostream& progress) {
  ControllerReproduceOptions options;
  options.emulator_seconds = o.best_seconds;
  options.controller_seconds = o.controller_seconds;
  options.scenes = o.controller_scenes;
  options.seed = o.seed;
  absl::StatusOr<std::vector<ControllerRow>> rows =
      ReproduceControllers(runner, options, progress);
  if (!rows.ok()) return FailServer(o.flags.json, rows.status());
  const std::string path = o.out + "/controllers.md";
  std::error_code error;
  std::filesystem::create_directories(o.out, error);
  absl::Status written = WriteOutput(path, ControllerReport(options, *rows));
  if (!written.ok()) return FailServer(o.flags.json, written);
  if (o.flags.json) {
    std::cout << "{\"report\": \"" << path << "\"}\n";
  } else {
    std::cout << "report: " << path << "\n";
  }
  return 0;
}

}  // namespace

void AddReproduceCommand(CLI::App* app, ReproduceOptions* o) {
  CLI::App* cmd = app->add_subcommand(
      "reproduce",
      "train the seed's Figure 4.1 and Table 4.1 (and with --best the tuned "
      "recipes) and write a report folder");
  o->command = cmd;
  AddRemoteFlags(cmd, &o->flags);
  o->server_option = cmd->get_option("--server");
  cmd->add_option("--server-binary", o->server_binary,
                  "roboemu-server to start when no --server is given "
                  "(default: the one beside this executable)");
  cmd->add_option("--server-threads", o->server_threads,
                  "compute threads of the embedded server")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_option("--out", o->out, "report folder")->capture_default_str();
  cmd->add_flag("--quick", o->quick,
                "about a minute: fewer seeds, cycles and test patterns");
  cmd->add_flag("--best", o->best,
                "also train best_en1 ... best_dyn1 against the bars");
  cmd->add_option("--seeds", o->seeds,
                  "Figure 4.1 seeds per preset (default 5, quick 2)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--figure-cycles", o->figure_cycles,
                  "Figure 4.1 cycles (default 10000, quick 2000)")
      ->check(CLI::Range(int64_t{10}, int64_t{10000000}));
  cmd->add_option("--table-cycles", o->table_cycles,
                  "Table 4.1 max_cycles (default: each preset's)")
      ->check(CLI::Range(int64_t{1}, int64_t{100000000}));
  cmd->add_option("--table-seconds", o->table_seconds,
                  "time budget per Table 4.1 job (default 180, quick 6)")
      ->check(CLI::Range(0.1, 86400.0));
  cmd->add_option("--best-seconds", o->best_seconds,
                  "time budget per --best job (default 540, quick 8)")
      ->check(CLI::Range(0.1, 86400.0));
  cmd->add_option("--test-patterns", o->test_patterns,
                  "fresh test patterns (default 5000, quick 1000)")
      ->check(CLI::Range(10, 1000000));
  cmd->add_option("--draws", o->draws,
                  "10-pattern test draws (default 1000, quick 200)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", o->seed, "first job seed")->capture_default_str();
  cmd->add_flag("--controllers", o->controllers,
                "only the controllers' comparison (docs/model.md §10): "
                "through the best emulators, a weaker one, the analytical "
                "models, and the rule baseline");
  cmd->add_option("--controller-seconds", o->controller_seconds,
                  "time budget per controller job (default 600, quick 10); "
                  "the emulator jobs take --best-seconds")
      ->check(CLI::Range(0.1, 86400.0));
  cmd->add_option("--controller-scenes", o->controller_scenes,
                  "fresh evaluation scenes per task (default 1000, quick "
                  "200)")
      ->check(CLI::Range(1, 100000));
}

void ResolveReproduceDefaults(ReproduceOptions* o) {
  auto set = [](auto* field, auto full, auto quick, bool is_quick) {
    if (*field == 0) *field = is_quick ? quick : full;
  };
  set(&o->seeds, 5, 2, o->quick);
  set(&o->figure_cycles, int64_t{10000}, int64_t{2000}, o->quick);
  set(&o->table_seconds, 180.0, 6.0, o->quick);
  set(&o->best_seconds, 540.0, 8.0, o->quick);
  set(&o->test_patterns, 5000, 1000, o->quick);
  set(&o->draws, 1000, 200, o->quick);
  set(&o->controller_seconds, 600.0, 10.0, o->quick);
  set(&o->controller_scenes, 1000, 200, o->quick);
}

int RunReproduceCommand(ReproduceOptions o) {
  ResolveReproduceDefaults(&o);
  // With --json the progress goes to stderr and stdout gets one JSON line.
  std::ostream& progress = o.flags.json ? std::cerr : std::cout;
  const absl::Time start = absl::Now();
  absl::StatusOr<JobRunner> runner = JobRunner::OpenOrStartEmbedded(
      o.flags, o.server_option != nullptr && o.server_option->count() > 0,
      o.server_binary, o.server_threads, progress);
  if (!runner.ok()) return FailServer(o.flags.json, runner.status());

  if (o.controllers) return ReportControllers(o, *runner, progress);

  ReproduceReport report;
  report.quick = o.quick;
  report.seeds = o.seeds;
  report.figure_cycles = o.figure_cycles;
  report.table_seconds = o.table_seconds;
  report.best_seconds = o.best_seconds;
  report.test_patterns = o.test_patterns;
  report.draws = o.draws;

  progress << "== Figure 4.1\n";
  absl::StatusOr<std::vector<JobOutcome>> figure =
      runner->Run(FigureJobs(o), /*export_models=*/false, progress);
  if (!figure.ok()) return FailServer(o.flags.json, figure.status());
  for (size_t p = 0; p < FigurePresets().size(); ++p) {
    FigureSeries series;
    series.preset = FigurePresets()[p];
    for (int s = 0; s < o.seeds; ++s) {
      series.runs.push_back((*figure)[p * o.seeds + s]);
    }
    report.figure.push_back(std::move(series));
  }

  progress << "== Table 4.1\n";
  absl::StatusOr<std::vector<JobOutcome>> table = runner->Run(
      ModelJobs(o, SeedTable41(), o.table_cycles, o.table_seconds, false),
      /*export_models=*/true, progress);
  if (!table.ok()) return FailServer(o.flags.json, table.status());
  absl::StatusOr<std::vector<EvaluatedModel>> table_models =
      Evaluate(o, SeedTable41(), *std::move(table), progress);
  if (!table_models.ok())
    return FailServer(o.flags.json, table_models.status());
  report.table = *std::move(table_models);

  if (o.best) {
    progress << "== Best recipes\n";
    absl::StatusOr<std::vector<JobOutcome>> best =
        runner->Run(ModelJobs(o, BestBars(), 0, o.best_seconds, true),
                    /*export_models=*/true, progress);
    if (!best.ok()) return FailServer(o.flags.json, best.status());
    absl::StatusOr<std::vector<EvaluatedModel>> best_models =
        Evaluate(o, BestBars(), *std::move(best), progress);
    if (!best_models.ok())
      return FailServer(o.flags.json, best_models.status());
    report.best = *std::move(best_models);
  }

  report.total_seconds = absl::ToDoubleSeconds(absl::Now() - start);
  absl::Status status = WriteReproduceReport(report, o.out);
  if (!status.ok()) return FailServer(o.flags.json, status);
  if (o.flags.json) {
    std::cout << "{\"report\": \"" << o.out << "/report.md\"}\n";
  } else {
    std::cout << "report: " << o.out << "/report.md\n";
  }
  return 0;
}

}  // namespace roboemu::client

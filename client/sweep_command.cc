#include "client/sweep_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "client/algorithm_names.h"
#include "client/command_error.h"
#include "client/csv.h"
#include "client/encoding_names.h"
#include "client/preset_names.h"
#include "client/report_charts.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/presets.h"
#include "core/emulator/trained_emulator.h"

namespace roboemu::client {
namespace {

// One grid point's coordinates; -1 / "" = the base's value.
struct GridPoint {
  int hidden = -1, patterns = -1, layers = -1;
  std::string algorithm, encoding;
};

std::string Label(const std::string& emulator, const GridPoint& g) {
  std::vector<std::string> parts = {emulator};
  if (g.hidden > 0) parts.push_back(absl::StrCat("h", g.hidden));
  if (g.patterns > 0) parts.push_back(absl::StrCat("p", g.patterns));
  if (!g.algorithm.empty()) parts.push_back(g.algorithm);
  if (g.layers > 0) parts.push_back(absl::StrCat("L", g.layers));
  if (!g.encoding.empty()) parts.push_back(g.encoding);
  return absl::StrJoin(parts, " ");
}

// The trained network's hidden layers and parameter count (weights and
// biases). From the exported text when there is one: the server's model
// metadata leaves hidden_layers and network_inputs / network_outputs unset,
// which would count a per-sensor or deep network as a one-layer
// whole-vehicle one.
struct NetworkSize {
  int layers = 1;
  int64_t parameters = 0;
};
NetworkSize SizeOf(const JobOutcome& r) {
  NetworkSize size;
  if (!r.serialized.empty()) {
    absl::StatusOr<std::shared_ptr<const TrainedEmulator>> emulator =
        TrainedEmulator::Parse(r.serialized);
    if (emulator.ok()) {
      size.layers = std::max(1, (*emulator)->network().hidden_layers);
      size.parameters = (*emulator)->network().weights.size();
      return size;
    }
  }
  const v1::Model& m = r.model;
  const int64_t in =
      m.network_inputs() > 0 ? m.network_inputs() : m.num_inputs();
  const int64_t out =
      m.network_outputs() > 0 ? m.network_outputs() : m.num_outputs();
  const int64_t h = m.hidden_units();
  size.layers = std::max(1, m.hidden_layers());
  size.parameters =
      in * h + h + (size.layers - 1) * (h * h + h) + h * out + out;
  return size;
}

std::string Num(double v) {
  return std::isfinite(v) ? absl::StrFormat("%.3g", v) : "-";
}

template <typename T>
std::vector<T> OrUnset(const std::vector<T>& axis, T unset) {
  return axis.empty() ? std::vector<T>{unset} : axis;
}

}  // namespace

void AddSweepCommand(CLI::App* app, SweepOptions* o) {
  CLI::App* cmd = app->add_subcommand(
      "sweep", "train a grid of jobs and tabulate accuracy vs size vs time");
  o->command = cmd;
  AddRemoteFlags(cmd, &o->flags);
  o->server_option = cmd->get_option("--server");
  cmd->add_option("--server-binary", o->server_binary,
                  "roboemu-server to start when no --server is given");
  cmd->add_option("--server-threads", o->server_threads,
                  "compute threads of the embedded server")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_option("--out", o->out, "folder for sweep.md, sweep.csv, sweep.svg")
      ->capture_default_str();
  cmd->add_option("--emulator", o->emulator, "standard emulator")
      ->check(CLI::IsMember(StandardEmulatorNames()));
  cmd->add_option("--preset", o->preset,
                  "preset whose options every grid point overrides");
  cmd->add_option("--hidden", o->hidden, "hidden units, comma-separated")
      ->delimiter(',')
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--patterns", o->patterns,
                  "training patterns, comma-separated")
      ->delimiter(',')
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--algorithms", o->algorithms,
                  "online_fresh|online_cycled|batch|rprop|adam|lm, "
                  "comma-separated")
      ->delimiter(',');
  cmd->add_option("--layers", o->layers, "hidden layers, comma-separated")
      ->delimiter(',')
      ->check(CLI::Range(1, 4));
  cmd->add_option("--encodings", o->encodings,
                  absl::StrCat("input encodings, comma-separated; each is "
                               "seed or a '+'-joined set of ",
                               absl::StrJoin(EncodingTokens(), ", "),
                               " (e.g. per_sensor+cos_sin+relative)"))
      ->delimiter(',');
  cmd->add_option("--max-seconds", o->max_seconds, "time budget per job")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 86400.0));
  cmd->add_option("--max-cycles", o->max_cycles,
                  "max_cycles per job (default: the preset's)")
      ->check(CLI::Range(int64_t{1}, int64_t{100000000}));
  cmd->add_option("--test-patterns", o->test_patterns, "fresh test patterns")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", o->seed, "seed of every job")
      ->capture_default_str();
}

absl::StatusOr<std::vector<JobSpec>> BuildSweepJobs(const SweepOptions& o) {
  if (o.emulator.empty() && o.preset.empty()) {
    return absl::InvalidArgumentError(
        "sweep: --emulator or --preset is required");
  }
  std::string emulator = o.emulator;
  if (!o.preset.empty()) {
    absl::StatusOr<Preset> preset = PresetFromFlag(o.preset, "--preset");
    if (!preset.ok()) return preset.status();
    if (emulator.empty()) emulator = preset->emulator;
  }
  for (const std::string& a : o.algorithms) {
    if (AlgorithmNames().count(a) == 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("--algorithms: unknown algorithm \"", a, "\" (one of ",
                       "online_fresh, online_cycled, batch, rprop, adam, lm)"));
    }
  }
  // Each item parsed once, with its canonical name.
  std::vector<std::pair<std::string, v1::EmulatorEncoding>> encodings;
  for (const std::string& item : o.encodings) {
    absl::StatusOr<v1::EmulatorEncoding> e =
        ParseEncodingName(item, "--encodings");
    if (!e.ok()) return e.status();
    encodings.push_back({EncodingName(*e), *e});
  }
  if (encodings.empty()) encodings.push_back({"", v1::EmulatorEncoding()});
  std::vector<JobSpec> jobs;
  for (int hidden : OrUnset(o.hidden, -1)) {
    for (int patterns : OrUnset(o.patterns, -1)) {
      for (const std::string& algorithm :
           OrUnset(o.algorithms, std::string())) {
        for (int layers : OrUnset(o.layers, -1)) {
          for (const auto& [encoding_name, encoding] : encodings) {
            const GridPoint g{hidden, patterns, layers, algorithm,
                              encoding_name};
            JobSpec job;
            job.label = Label(emulator, g);
            v1::StartJobRequest& r = job.request;
            if (!o.preset.empty()) r.set_preset(o.preset);
            if (!o.emulator.empty()) r.set_standard_emulator(o.emulator);
            r.set_display_name("sweep " + job.label);
            v1::TrainingOptions* t = r.mutable_options();
            if (hidden > 0) t->set_hidden_units(hidden);
            if (patterns > 0) t->set_training_patterns(patterns);
            if (!algorithm.empty())
              t->set_algorithm(AlgorithmNames().at(algorithm));
            if (layers > 0) t->set_hidden_layers(layers);
            if (!encoding_name.empty()) *t->mutable_encoding() = encoding;
            t->set_max_seconds(o.max_seconds);
            if (o.max_cycles > 0) t->set_max_cycles(o.max_cycles);
            t->set_test_patterns(o.test_patterns);
            t->set_seed(o.seed);
            jobs.push_back(std::move(job));
          }
        }
      }
    }
  }
  return jobs;
}

namespace {

// The training set size the server uses for `request`: its own, else its
// preset's, else the engine default (as the server resolves it).
int TrainingPatterns(const v1::StartJobRequest& request) {
  if (request.options().has_training_patterns()) {
    return request.options().training_patterns();
  }
  absl::StatusOr<Preset> preset = FindPreset(request.preset());
  return preset.ok() ? preset->options.training_patterns
                     : TrainingOptions{}.training_patterns;
}

}  // namespace

int RunSweepCommand(const SweepOptions& o) {
  absl::StatusOr<std::vector<JobSpec>> jobs = BuildSweepJobs(o);
  if (!jobs.ok()) return FailUsage(o.flags.json, jobs.status());
  std::ostream& progress = o.flags.json ? std::cerr : std::cout;
  absl::StatusOr<JobRunner> runner = JobRunner::OpenOrStartEmbedded(
      o.flags, o.server_option != nullptr && o.server_option->count() > 0,
      o.server_binary, o.server_threads, progress);
  if (!runner.ok()) return FailServer(o.flags.json, runner.status());
  absl::StatusOr<std::vector<JobOutcome>> outcomes =
      runner->Run(*jobs, /*export_models=*/true, progress);
  if (!outcomes.ok()) return FailServer(o.flags.json, outcomes.status());

  std::string csv =
      "label,job_id,emulator,encoding,layers,hidden,patterns,algorithm,"
      "parameters,cycles,seconds,train_rms_pct,test_rms_pct\n";
  std::string md =
      "| emulator | encoding | layers | hidden | patterns | algorithm | "
      "parameters | cycles | seconds | train % | test % |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<ScatterPoint> points;
  std::vector<std::string> groups;
  for (size_t i = 0; i < outcomes->size(); ++i) {
    const JobOutcome& r = (*outcomes)[i];
    const v1::Job& job = r.job;
    const v1::Model& m = r.model;
    const v1::TrainingOptions& t = (*jobs)[i].request.options();
    const std::string encoding =
        t.has_encoding() ? EncodingName(t.encoding()) : "preset";
    const NetworkSize size = SizeOf(r);
    const std::string algorithm = v1::Algorithm_Name(m.algorithm())
                                      .substr(std::string("ALGORITHM_").size());
    const std::vector<std::string> fields = {
        r.label,
        job.id(),
        m.spec().name(),
        encoding,
        absl::StrCat(size.layers),
        absl::StrCat(m.hidden_units()),
        absl::StrCat(TrainingPatterns((*jobs)[i].request)),
        absl::AsciiStrToLower(algorithm),
        absl::StrCat(size.parameters),
        absl::StrCat(job.cycles()),
        FormatNumber(job.elapsed_seconds()),
        FormatNumber(job.train_rms_pct()),
        FormatNumber(job.test_rms_pct())};
    absl::StrAppend(&csv, absl::StrJoin(fields, ","), "\n");
    absl::StrAppend(
        &md, absl::StrFormat("| %s | %s | %s | %s | %s | %s | %s | %d | %.1f | "
                             "%s | %s |\n",
                             fields[2], fields[3], fields[4], fields[5],
                             fields[6], fields[7], fields[8], job.cycles(),
                             job.elapsed_seconds(), Num(job.train_rms_pct()),
                             Num(job.test_rms_pct())));
    const std::string group = absl::StrCat(fields[7], " ", fields[3]);
    auto it = std::find(groups.begin(), groups.end(), group);
    if (it == groups.end()) it = groups.insert(groups.end(), group);
    points.push_back(
        {job.elapsed_seconds(), job.test_rms_pct(),
         static_cast<int>(it - groups.begin()),
         absl::StrCat(r.label, ": ", Num(job.test_rms_pct()), " % in ",
                      Num(job.elapsed_seconds()), " s")});
  }
  std::error_code error;
  std::filesystem::create_directories(o.out, error);
  const std::vector<std::pair<std::string, std::string>> files = {
      {"sweep.csv", csv},
      {"sweep.md", md},
      {"sweep.svg",
       RenderScatterChart(points, groups,
                          {"sweep: test rms_pct vs training time",
                           "training seconds", "test rms_pct (log scale)"})}};
  for (const auto& [name, text] : files) {
    const std::string path = absl::StrCat(o.out, "/", name);
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      return FailServer(o.flags.json, absl::PermissionDeniedError(
                                          absl::StrCat("cannot write ", path)));
    }
  }
  std::cout << md << "sweep: " << o.out << "/sweep.md\n";
  return 0;
}

}  // namespace roboemu::client

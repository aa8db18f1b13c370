#include "client/train_command.h"

#include <iostream>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "api/names.h"
#include "client/algorithm_names.h"
#include "client/command_error.h"
#include "client/encoding_names.h"
#include "client/job_follower.h"
#include "client/json_output.h"
#include "client/preset_names.h"
#include "client/progress_lines.h"
#include "client/stubs.h"

namespace roboemu::client {

void AddTrainCommand(CLI::App* app, TrainOptions* options) {
  v1::TrainingOptions* o = options->request.mutable_options();
  CLI::App* t = AddRemoteCommand(app, "train", "start a training job (server)",
                                 &options->flags);
  options->command = t;
  t->add_option_function<std::string>(
      "--preset",
      [options](const std::string& v) { options->request.set_preset(v); },
      "preset of docs/model.md §8 (en1v4, en1v10, dyn1v1, ...)");
  t->add_option("--emulator", options->emulator,
                "standard emulator (en1..en4, dyn1, en1_wide)");
  t->add_option_function<std::string>(
      "--name",
      [options](const std::string& v) { options->request.set_display_name(v); },
      "display name");
  t->add_option_function<int>(
      "--hidden", [o](int v) { o->set_hidden_units(v); },
      "hidden units (per hidden layer)");
  t->add_option_function<int>(
      "--layers", [o](int v) { o->set_hidden_layers(v); },
      "tanh hidden layers, 1-4 (above 1: batch, rprop or adam)");
  t->add_option("--encoding", options->encoding,
                absl::StrCat("input encoding: seed or a '+'-joined set of ",
                             absl::StrJoin(EncodingTokens(), ", "),
                             " (default: the preset's)"));
  t->add_option_function<std::string>(
       "--algorithm",
       [o](const std::string& v) { o->set_algorithm(AlgorithmNames().at(v)); },
       "online_fresh|online_cycled|batch|rprop|adam|lm")
      ->check(CLI::IsMember(
          {"online_fresh", "online_cycled", "batch", "rprop", "adam", "lm"}));
  t->add_option_function<std::string>(
       "--precision",
       [o](const std::string& v) {
         o->set_precision(v == "float" ? v1::PRECISION_FLOAT
                                       : v1::PRECISION_DOUBLE);
       },
       "float|double")
      ->check(CLI::IsMember({"float", "double"}));
  t->add_option_function<int>(
      "--patterns", [o](int v) { o->set_training_patterns(v); },
      "training patterns P");
  t->add_option_function<int>(
      "--test-patterns", [o](int v) { o->set_test_patterns(v); },
      "test patterns");
  t->add_option_function<uint64_t>(
      "--seed", [o](uint64_t v) { o->set_seed(v); }, "random seed");
  t->add_option_function<int64_t>(
      "--max-cycles", [o](int64_t v) { o->set_max_cycles(v); },
      "stop after this many cycles");
  t->add_option_function<double>(
      "--target-rms", [o](double v) { o->set_target_rms_pct(v); },
      "stop at this training rms_pct (0 disables)");
  t->add_option_function<double>(
      "--max-seconds", [o](double v) { o->set_max_seconds(v); },
      "stop after this many seconds (0 disables)");
  t->add_option_function<double>(
      "--learning-rate",
      [o](double v) {
        o->set_learning_rate_hidden(v);
        o->set_learning_rate_output(v);
      },
      "both gradient-descent learning rates");
  t->add_option_function<double>(
      "--learning-rate-hidden",
      [o](double v) { o->set_learning_rate_hidden(v); }, "hidden layer rate");
  t->add_option_function<double>(
      "--learning-rate-output",
      [o](double v) { o->set_learning_rate_output(v); }, "output layer rate");
  t->add_option_function<double>(
      "--momentum", [o](double v) { o->set_momentum(v); }, "momentum (en1v8)");
  t->add_option_function<bool>(
      "--adaptive-rates", [o](bool v) { o->set_adaptive_rates(v); },
      "adaptive rates (en1v6): true|false");
  t->add_option_function<bool>(
      "--reverse-bad-steps", [o](bool v) { o->set_reverse_bad_steps(v); },
      "undo cycles that raise E (en1v7): true|false");
  t->add_option_function<bool>(
      "--weight-noise", [o](bool v) { o->set_weight_noise(v); },
      "weight noise on stalls (en1v10): true|false");
  t->add_option_function<double>(
      "--adam-learning-rate", [o](double v) { o->set_adam_learning_rate(v); },
      "Adam learning rate");
  t->add_option_function<int>(
      "--adam-minibatches", [o](int v) { o->set_adam_minibatches(v); },
      "Adam minibatches per cycle");
  t->add_option_function<int>(
      "--chunk-size", [o](int v) { o->set_chunk_size(v); },
      "patterns per gradient chunk");
  t->add_option_function<int>(
      "--max-threads", [o](int v) { o->set_max_threads(v); },
      "the job's share of the server's pool (0 = all of it)");
  t->add_option_function<int>(
      "--report-every", [o](int v) { o->set_report_every(v); },
      "curve point every this many cycles");
  t->add_option_function<int64_t>(
      "--checkpoint-every", [o](int64_t v) { o->set_checkpoint_every(v); },
      "checkpoint every this many cycles, for `resume` (0 = never)");
  // A custom emulator: the base's spec with these overrides.
  v1::EmulatorSpec* spec = &options->custom_spec;
  bool* custom = &options->use_custom_spec;
  t->add_option_function<int>(
      "--obstacles",
      [spec, custom](int v) {
        spec->set_num_obstacles(v);
        *custom = true;
      },
      "custom spec: obstructing vehicles per scene");
  t->add_option_function<std::string>(
      "--env",
      [spec, custom](const std::string& v) {
        spec->mutable_environment()->set_name(v);
        *custom = true;
      },
      "custom spec: environment (straight, l_shape, open)");
  t->add_option_function<double>(
      "--sensor-range",
      [spec, custom](double v) {
        spec->mutable_vehicle()->set_sensor_range(v);
        *custom = true;
      },
      "custom spec: sensor range R");
  t->add_option_function<double>(
      "--vehicle-width",
      [spec, custom](double v) {
        spec->mutable_vehicle()->set_width(v);
        *custom = true;
      },
      "custom spec: vehicle width W");
  t->add_flag("--watch", options->watch, "show live progress until it ends");
  t->add_flag("--wait", options->wait, "block until the job ends");
}

int RunTrainCommand(const TrainOptions& options) {
  v1::StartJobRequest request = options.request;
  if (!options.emulator.empty()) {
    request.set_standard_emulator(options.emulator);
  }
  if (request.preset().empty() && options.emulator.empty()) {
    return FailUsage(options.flags.json,
                     absl::InvalidArgumentError(
                         "train: --preset or --emulator is required"));
  }
  std::string base = options.emulator;
  if (!request.preset().empty()) {
    absl::StatusOr<Preset> preset =
        PresetFromFlag(request.preset(), "--preset");
    if (!preset.ok()) return FailUsage(options.flags.json, preset.status());
    if (base.empty()) base = preset->emulator;
  }
  if (!options.encoding.empty()) {
    absl::StatusOr<v1::EmulatorEncoding> encoding =
        ParseEncodingName(options.encoding, "--encoding");
    if (!encoding.ok()) return FailUsage(options.flags.json, encoding.status());
    *request.mutable_options()->mutable_encoding() = *encoding;
  }
  if (options.use_custom_spec) {
    v1::EmulatorSpec spec = options.custom_spec;
    spec.set_base(base);
    *request.mutable_custom_emulator() = spec;
  }
  return StartAndFollowJob(options.flags, request, options.watch, options.wait);
}

int StartAndFollowJob(const RemoteFlags& flags,
                      const v1::StartJobRequest& request, bool watch,
                      bool wait) {
  auto stubs = OpenStubs(flags);
  if (!stubs.ok()) return FailServer(flags.json, stubs.status());
  v1::StartJobResponse started;
  absl::Status status = Call(flags, stubs->trainer.get(),
                             &v1::Trainer::Stub::StartJob, request, &started);
  if (!status.ok()) return FailServer(flags.json, status);
  if (!watch && !wait) {
    std::cout << (flags.json ? ToJson(started.job()) : started.job_id())
              << "\n";
    return 0;
  }
  // --watch --json: the points and then the job, one JSON object a line;
  // --wait: only the job at the end.
  WatchPrinter printer(WatchPrinter::ToStdout(
      watch ? InteractiveMode(flags.json) : WatchMode::kSilent));
  if (!flags.json) std::cout << "job " << started.job_id() << "\n";
  absl::StatusOr<v1::Job> job = FollowJob(*stubs, started.job_id(), &printer);
  if (!job.ok()) return FailServer(flags.json, job.status());
  if (!watch) PrintReply(flags.json, *job, JobSummary(*job));
  if (job->state() == v1::JOB_STATE_FAILED ||
      job->state() == v1::JOB_STATE_INTERRUPTED) {
    std::cerr << "roboemu: job " << job->id() << " "
              << api::JobStateName(job->state()) << ": " << job->error()
              << "\n";
    return 1;
  }
  return 0;
}

}  // namespace roboemu::client

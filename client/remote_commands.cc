#include "client/remote_commands.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "client/algorithm_names.h"
#include "client/encoding_names.h"
#include "client/csv.h"
#include "client/plot_command.h"
#include "client/render_command.h"
#include "client/simulate_command.h"
#include "client/svg.h"
#include "client/terminal_chart.h"
#include "core/world/environment.h"
#include "core/emulator/presets.h"
#include "core/world/sensors.h"
#include "core/world/vehicle.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"

namespace roboemu::client {
namespace {

using RowMatrixXd =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Rows per Query request: keeps each message well under the size limits.
constexpr int kQueryBatchRows = 4096;

const std::map<std::string, v1::JobState>& StateNames() {
  static const auto* names = new std::map<std::string, v1::JobState>{
      {"queued", v1::JOB_STATE_QUEUED},
      {"running", v1::JOB_STATE_RUNNING},
      {"succeeded", v1::JOB_STATE_SUCCEEDED},
      {"stopped", v1::JOB_STATE_STOPPED},
      {"failed", v1::JOB_STATE_FAILED},
      {"interrupted", v1::JOB_STATE_INTERRUPTED}};
  return *names;
}

std::string StateName(v1::JobState state) {
  for (const auto& [name, s] : StateNames()) {
    if (s == state) return name;
  }
  return "unspecified";
}

std::string StopReasonName(v1::StopReason reason) {
  switch (reason) {
    case v1::STOP_REASON_MAX_CYCLES:
      return "max_cycles";
    case v1::STOP_REASON_TARGET_REACHED:
      return "target_reached";
    case v1::STOP_REASON_TIME_LIMIT:
      return "time_limit";
    case v1::STOP_REASON_STOP_REQUESTED:
      return "stop_requested";
    default:
      return "-";
  }
}

int Usage(absl::Status status) { return ReportError(UsageError(status)); }
int Server(absl::Status status) { return ReportError(ServerError(status)); }

// The stubs of one connection.
struct Stubs {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::Trainer::Stub> trainer;
  std::unique_ptr<v1::Emulators::Stub> emulators;
};

absl::StatusOr<Stubs> Open(const RemoteFlags& flags) {
  auto channel = Connect(flags);
  if (!channel.ok()) return channel.status();
  Stubs s;
  s.channel = *channel;
  s.trainer = v1::Trainer::NewStub(s.channel);
  s.emulators = v1::Emulators::NewStub(s.channel);
  return s;
}

// One unary call with the flags' deadline.
template <typename Stub, typename Req, typename Resp>
absl::Status Call(const RemoteFlags& flags, Stub* stub,
                  grpc::Status (Stub::*method)(grpc::ClientContext*, const Req&,
                                               Resp*),
                  const Req& request, Resp* response) {
  grpc::ClientContext context;
  SetDeadline(flags, &context);
  return FromGrpc((stub->*method)(&context, request, response));
}

std::string Pct(double v) {
  return std::isfinite(v) ? absl::StrFormat("%.4g", v) : "-";
}

void AppendPoint(const v1::CurvePoint& p, Curve* curve) {
  curve->cycle.push_back(static_cast<double>(p.cycle()));
  curve->train_rms_pct.push_back(p.train_rms_pct());
  curve->test_rms_pct.push_back(p.test_rms_pct());
}

std::string ProgressLine(const v1::CurvePoint& p) {
  std::string line = absl::StrFormat(
      "cycle %6d  train %8s%%  test %8s%%  lr %.3g/%.3g  %.1fs", p.cycle(),
      Pct(p.train_rms_pct()), Pct(p.test_rms_pct()), p.learning_rate_hidden(),
      p.learning_rate_output(), p.elapsed_seconds());
  if (p.noise_applied()) absl::StrAppend(&line, "  noise");
  if (p.step_reversed()) absl::StrAppend(&line, "  reversed");
  return line;
}

std::string JobSummary(const v1::Job& job) {
  std::string s = absl::StrFormat(
      "job %s %s: %d cycles, train %s%%, test %s%%, %.1fs, stop %s", job.id(),
      StateName(job.state()), job.cycles(), Pct(job.train_rms_pct()),
      Pct(job.test_rms_pct()), job.elapsed_seconds(),
      StopReasonName(job.stop_reason()));
  if (!job.model_id().empty()) absl::StrAppend(&s, ", model ", job.model_id());
  if (!job.error().empty()) absl::StrAppend(&s, ", error: ", job.error());
  return s;
}

int TerminalColumns() {
  winsize ws{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 20) {
    return ws.ws_col;
  }
  return 80;
}

enum class WatchMode { kSilent, kPlain, kLive };

// Follows the job's curve until its final message. kLive redraws a
// progress line and the chart in place (ANSI cursor-up + clear), at most
// ten times a second; kPlain prints a progress line for the first point and
// then at most one every half second (so a log stays readable when cycles
// take microseconds), the last point's, and the chart at the end. No deadline:
// a watch lasts as long as the job.
absl::StatusOr<v1::Job> FollowJob(const Stubs& stubs, const std::string& id,
                                  WatchMode mode, std::ostream& out,
                                  Curve* curve) {
  grpc::ClientContext context;
  v1::WatchJobRequest request;
  request.set_job_id(id);
  auto reader = stubs.trainer->WatchJob(&context, request);
  v1::WatchJobResponse event;
  std::optional<v1::Job> final_job;
  TerminalChartOptions chart;
  chart.width = std::max(20, TerminalColumns() - 14);
  int drawn_lines = 0;
  absl::Time last_draw = absl::InfinitePast();
  std::string last_line = "waiting for the first cycle...";
  auto redraw = [&](bool force) {
    if (mode != WatchMode::kLive) return;
    const absl::Time now = absl::Now();
    if (!force && now - last_draw < absl::Milliseconds(100)) return;
    last_draw = now;
    std::string text =
        absl::StrCat(last_line, "\n", RenderTerminalChart(*curve, chart));
    if (drawn_lines > 0) out << "\x1b[" << drawn_lines << "A\x1b[J";
    out << text << std::flush;
    drawn_lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  };
  absl::Time last_print = absl::InfinitePast();
  bool last_printed = true;
  redraw(true);
  while (reader->Read(&event)) {
    if (event.has_point()) {
      AppendPoint(event.point(), curve);
      last_line = ProgressLine(event.point());
      last_printed = false;
      if (mode == WatchMode::kPlain &&
          absl::Now() - last_print >= absl::Milliseconds(500)) {
        out << last_line << "\n" << std::flush;
        last_print = absl::Now();
        last_printed = true;
      }
      redraw(false);
    } else if (event.has_final_job()) {
      final_job = event.final_job();
    }
  }
  const grpc::Status status = reader->Finish();
  if (!status.ok()) return FromGrpc(status);
  if (!final_job.has_value()) {
    return absl::UnavailableError("watch ended without the job's final state");
  }
  if (mode == WatchMode::kLive) {
    last_line = JobSummary(*final_job);
    redraw(true);
  } else if (mode == WatchMode::kPlain) {
    if (!last_printed) out << last_line << "\n";
    out << RenderTerminalChart(*curve, chart) << JobSummary(*final_job) << "\n"
        << std::flush;
  }
  return *final_job;
}

WatchMode InteractiveMode(bool json) {
  if (json) return WatchMode::kPlain;
  return isatty(STDOUT_FILENO) ? WatchMode::kLive : WatchMode::kPlain;
}

void PrintJob(const v1::Job& job) {
  std::cout << "id: " << job.id() << "\n"
            << "name: " << job.display_name() << "\n"
            << "state: " << StateName(job.state()) << "\n"
            << "preset: " << job.request().preset() << "\n"
            << "cycles: " << job.cycles() << "\n"
            << "train_rms_pct: " << Pct(job.train_rms_pct()) << "\n"
            << "test_rms_pct: " << Pct(job.test_rms_pct()) << "\n"
            << "elapsed_seconds: "
            << absl::StrFormat("%.3f", job.elapsed_seconds()) << "\n"
            << "stop_reason: " << StopReasonName(job.stop_reason()) << "\n"
            << "model: " << job.model_id() << "\n";
  if (!job.error().empty()) std::cout << "error: " << job.error() << "\n";
}

std::string KindName(v1::EmulatorKind kind) {
  switch (kind) {
    case v1::EMULATOR_KIND_SENSORS:
      return "sensors";
    case v1::EMULATOR_KIND_DYNAMICS:
      return "dynamics";
    default:
      return "?";
  }
}

absl::StatusOr<std::vector<double>> ParseNumbers(absl::string_view text,
                                                 absl::string_view flag,
                                                 int count) {
  std::vector<absl::string_view> parts = absl::StrSplit(text, ',');
  if (static_cast<int>(parts.size()) != count) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: must be %d comma-separated numbers, got \"%s\"",
                        flag, count, text));
  }
  std::vector<double> v(count);
  for (int i = 0; i < count; ++i) {
    if (!absl::SimpleAtod(absl::StripAsciiWhitespace(parts[i]), &v[i]) ||
        !std::isfinite(v[i])) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s: component %d must be a finite number, got \"%s\"", flag, i + 1,
          parts[i]));
    }
  }
  return v;
}

// Queries `inputs` (rows x num_inputs) in batches; fills outputs (rows x
// num_outputs) and, with jacobians, jac (rows x num_outputs*num_inputs).
absl::Status QueryRows(const RemoteFlags& flags, const Stubs& stubs,
                       const v1::Model& model, const MatrixXd& inputs,
                       bool jacobian, MatrixXd* outputs, MatrixXd* jac) {
  const int n_in = model.num_inputs(), n_out = model.num_outputs();
  outputs->resize(inputs.rows(), n_out);
  if (jacobian) jac->resize(inputs.rows(), n_out * n_in);
  for (Eigen::Index start = 0; start < inputs.rows();
       start += kQueryBatchRows) {
    const Eigen::Index end =
        std::min<Eigen::Index>(inputs.rows(), start + kQueryBatchRows);
    v1::QueryRequest request;
    request.set_model_id(model.id());
    request.set_want_jacobian(jacobian);
    for (Eigen::Index r = start; r < end; ++r) {
      v1::Row* row = request.add_inputs();
      for (int c = 0; c < n_in; ++c) row->add_values(inputs(r, c));
    }
    v1::QueryResponse response;
    absl::Status status = Call(flags, stubs.emulators.get(),
                               &v1::Emulators::Stub::Query, request, &response);
    if (!status.ok()) return status;
    if (response.outputs_size() != end - start ||
        (jacobian && response.jacobians_size() != end - start)) {
      return absl::InternalError(
          absl::StrFormat("server returned %d rows for %d inputs",
                          response.outputs_size(), end - start));
    }
    for (Eigen::Index r = start; r < end; ++r) {
      const v1::Row& row = response.outputs(r - start);
      if (row.values_size() != n_out) {
        return absl::InternalError("server returned a row of the wrong width");
      }
      for (int c = 0; c < n_out; ++c) (*outputs)(r, c) = row.values(c);
      if (jacobian) {
        const v1::Row& j = response.jacobians(r - start);
        if (j.values_size() != n_out * n_in) {
          return absl::InternalError("server returned a bad Jacobian");
        }
        for (int c = 0; c < n_out * n_in; ++c) (*jac)(r, c) = j.values(c);
      }
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<v1::Model> GetModel(const RemoteFlags& flags, const Stubs& stubs,
                                   const std::string& id) {
  v1::GetModelRequest request;
  request.set_model_id(id);
  v1::Model model;
  absl::Status status = Call(flags, stubs.emulators.get(),
                             &v1::Emulators::Stub::GetModel, request, &model);
  if (!status.ok()) return status;
  return model;
}

// ---- the commands ----------------------------------------------------------

int RunTrain(RemoteCli& cli) {
  v1::StartJobRequest request = cli.train_request;
  if (!cli.train_emulator.empty()) {
    request.set_standard_emulator(cli.train_emulator);
  }
  if (request.preset().empty() && cli.train_emulator.empty()) {
    return Usage(absl::InvalidArgumentError(
        "train: --preset or --emulator is required"));
  }
  if (!request.preset().empty()) {
    auto preset = FindPreset(request.preset());
    if (!preset.ok()) return Usage(preset.status());
  }
  if (!cli.train_encoding.empty()) {
    absl::StatusOr<v1::EmulatorEncoding> encoding =
        ParseEncodingName(cli.train_encoding, "--encoding");
    if (!encoding.ok()) return Usage(encoding.status());
    *request.mutable_options()->mutable_encoding() = *encoding;
  }
  if (cli.use_custom_spec) {
    v1::EmulatorSpec spec = cli.custom_spec;
    std::string base = cli.train_emulator;
    if (base.empty()) base = FindPreset(request.preset())->emulator;
    spec.set_base(base);
    *request.mutable_custom_emulator() = spec;
  }
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  v1::StartJobResponse started;
  absl::Status status = Call(cli.flags, stubs->trainer.get(),
                             &v1::Trainer::Stub::StartJob, request, &started);
  if (!status.ok()) return Server(status);
  if (!cli.train_watch && !cli.train_wait) {
    std::cout << (cli.flags.json ? ToJson(started.job()) : started.job_id())
              << "\n";
    return 0;
  }
  Curve curve;
  // With --json the progress goes to stderr so stdout stays one JSON line.
  std::ostream& progress = cli.flags.json ? std::cerr : std::cout;
  if (!cli.flags.json) progress << "job " << started.job_id() << "\n";
  auto job = FollowJob(
      *stubs, started.job_id(),
      cli.train_watch ? InteractiveMode(cli.flags.json) : WatchMode::kSilent,
      progress, &curve);
  if (!job.ok()) return Server(job.status());
  if (cli.flags.json) {
    std::cout << ToJson(*job) << "\n";
  } else if (!cli.train_watch) {
    std::cout << JobSummary(*job) << "\n";
  }
  if (job->state() == v1::JOB_STATE_FAILED ||
      job->state() == v1::JOB_STATE_INTERRUPTED) {
    std::cerr << "roboemu: job " << job->id() << " " << StateName(job->state())
              << ": " << job->error() << "\n";
    return 1;
  }
  return 0;
}

int RunJobs(const RemoteCli& cli) {
  v1::ListJobsRequest request;
  if (!cli.jobs_state.empty()) {
    request.set_state(StateNames().at(cli.jobs_state));
  }
  request.set_page_size(cli.list_limit);
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  v1::ListJobsResponse response;
  absl::Status status = Call(cli.flags, stubs->trainer.get(),
                             &v1::Trainer::Stub::ListJobs, request, &response);
  if (!status.ok()) return Server(status);
  if (cli.flags.json) {
    std::cout << ToJson(response) << "\n";
    return 0;
  }
  std::cout << absl::StrFormat("%-24s %-11s %7s %9s %9s %-24s %s\n", "ID",
                               "STATE", "CYCLES", "TRAIN%", "TEST%", "MODEL",
                               "PRESET");
  for (const v1::Job& j : response.jobs()) {
    std::cout << absl::StrFormat(
        "%-24s %-11s %7d %9s %9s %-24s %s\n", j.id(), StateName(j.state()),
        j.cycles(), Pct(j.train_rms_pct()), Pct(j.test_rms_pct()),
        j.model_id().empty() ? "-" : j.model_id(),
        j.request().preset().empty() ? "-" : j.request().preset());
  }
  return 0;
}

int RunJob(const RemoteCli& cli, bool stop) {
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  v1::Job job;
  absl::Status status;
  if (stop) {
    v1::StopJobRequest request;
    request.set_job_id(cli.id);
    status = Call(cli.flags, stubs->trainer.get(), &v1::Trainer::Stub::StopJob,
                  request, &job);
  } else {
    v1::GetJobRequest request;
    request.set_job_id(cli.id);
    status = Call(cli.flags, stubs->trainer.get(), &v1::Trainer::Stub::GetJob,
                  request, &job);
  }
  if (!status.ok()) return Server(status);
  if (cli.flags.json) {
    std::cout << ToJson(job) << "\n";
  } else if (stop) {
    std::cout << JobSummary(job) << "\n";
  } else {
    PrintJob(job);
  }
  return 0;
}

int RunResume(const RemoteCli& cli) {
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  v1::ResumeJobRequest request;
  request.set_job_id(cli.id);
  v1::Job job;
  absl::Status status = Call(cli.flags, stubs->trainer.get(),
                             &v1::Trainer::Stub::ResumeJob, request, &job);
  if (!status.ok()) return Server(status);
  if (cli.flags.json) {
    std::cout << ToJson(job) << "\n";
  } else {
    std::cout << "resumed " << JobSummary(job) << "\n";
  }
  return 0;
}

int RunStatus(const RemoteCli& cli) {
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  v1::ServerStatusResponse response;
  absl::Status status =
      Call(cli.flags, stubs->trainer.get(), &v1::Trainer::Stub::ServerStatus,
           v1::ServerStatusRequest(), &response);
  if (!status.ok()) return Server(status);
  if (cli.flags.json) {
    std::cout << ToJson(response) << "\n";
  } else {
    std::cout << FormatServerStatus(response);
  }
  return 0;
}

int RunWatch(const RemoteCli& cli) {
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  Curve curve;
  std::ostream& progress = cli.flags.json ? std::cerr : std::cout;
  auto job = FollowJob(*stubs, cli.id, InteractiveMode(cli.flags.json),
                       progress, &curve);
  if (!job.ok()) return Server(job.status());
  if (cli.flags.json) std::cout << ToJson(*job) << "\n";
  return 0;
}

int RunModels(const RemoteCli& cli) {
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  v1::ListModelsRequest request;
  request.set_page_size(cli.list_limit);
  v1::ListModelsResponse response;
  absl::Status status =
      Call(cli.flags, stubs->emulators.get(), &v1::Emulators::Stub::ListModels,
           request, &response);
  if (!status.ok()) return Server(status);
  if (cli.flags.json) {
    std::cout << ToJson(response) << "\n";
    return 0;
  }
  std::cout << absl::StrFormat("%-24s %-8s %-9s %-11s %9s %9s %-10s %s\n", "ID",
                               "KIND", "ENV", "SHAPE", "TRAIN%", "TEST%",
                               "PRESET", "JOB");
  for (const v1::Model& m : response.models()) {
    std::cout << absl::StrFormat(
        "%-24s %-8s %-9s %-11s %9s %9s %-10s %s\n", m.id(), KindName(m.kind()),
        m.environment().empty() ? "-" : m.environment(),
        absl::StrCat(m.num_inputs(), "-", m.hidden_units(), "-",
                     m.num_outputs()),
        Pct(m.train_rms_pct()), Pct(m.test_rms_pct()),
        m.preset().empty() ? "-" : m.preset(),
        m.job_id().empty() ? "-" : m.job_id());
  }
  return 0;
}

int RunModel(const RemoteCli& cli) {
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  auto model = GetModel(cli.flags, *stubs, cli.id);
  if (!model.ok()) return Server(model.status());
  if (cli.flags.json) {
    std::cout << ToJson(*model) << "\n";
    return 0;
  }
  const v1::Model& m = *model;
  std::cout << "id: " << m.id() << "\n"
            << "name: " << m.display_name() << "\n"
            << "job: " << m.job_id() << "\n"
            << "kind: " << KindName(m.kind()) << "\n"
            << "emulator: " << m.spec().name() << "\n"
            << "environment: " << m.environment() << "\n"
            << "preset: " << m.preset() << "\n"
            << "shape: " << m.num_inputs() << "-" << m.hidden_units() << "-"
            << m.num_outputs() << "\n"
            << "inputs: " << absl::StrJoin(m.input_names(), ",") << "\n"
            << "train_rms_pct: " << Pct(m.train_rms_pct()) << "\n"
            << "test_rms_pct: " << Pct(m.test_rms_pct()) << "\n"
            << "cycles: " << m.cycles() << "\n"
            << "wall_seconds: " << absl::StrFormat("%.3f", m.wall_seconds())
            << "\n"
            << "per-output test rms_pct:\n";
  for (int i = 0; i < m.test_rms_pct_per_output_size(); ++i) {
    const std::string name =
        i < m.output_names_size() ? m.output_names(i) : absl::StrCat(i);
    std::cout << absl::StrFormat("  %-8s %s\n", name,
                                 Pct(m.test_rms_pct_per_output(i)));
  }
  return 0;
}

int RunQuery(const RemoteCli& cli) {
  const int modes = (!cli.pose_text.empty() ? 1 : 0) +
                    (!cli.control_text.empty() ? 1 : 0) +
                    (!cli.input.empty() ? 1 : 0);
  if (modes != 1) {
    return Usage(absl::InvalidArgumentError(
        "query: give exactly one of --pose, --control or --input"));
  }
  if (!cli.obstacle_texts.empty() && cli.pose_text.empty()) {
    return Usage(absl::InvalidArgumentError("query: --obstacle needs --pose"));
  }
  // Parse what needs no server first, so usage errors don't wait on it.
  std::vector<double> one_row;
  if (!cli.pose_text.empty()) {
    auto pose = ParseNumbers(cli.pose_text, "--pose", 3);
    if (!pose.ok()) return Usage(pose.status());
    one_row = *pose;
    for (const std::string& text : cli.obstacle_texts) {
      auto o = ParseNumbers(text, "--obstacle", 3);
      if (!o.ok()) return Usage(o.status());
      one_row.insert(one_row.end(), o->begin(), o->end());
    }
  } else if (!cli.control_text.empty()) {
    auto c = ParseNumbers(cli.control_text, "--control", 3);
    if (!c.ok()) return Usage(c.status());
    one_row = *c;
  }
  std::string csv_text;
  if (!cli.input.empty()) {
    auto text = ReadInput(cli.input);
    if (!text.ok()) return Usage(text.status());
    csv_text = std::move(*text);
  }
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  auto model = GetModel(cli.flags, *stubs, cli.id);
  if (!model.ok()) return Server(model.status());
  const std::vector<std::string> in_header(model->input_names().begin(),
                                           model->input_names().end());
  MatrixXd inputs;
  if (cli.input.empty()) {
    const bool sensors = model->kind() == v1::EMULATOR_KIND_SENSORS;
    if (sensors == cli.pose_text.empty()) {
      return Usage(absl::InvalidArgumentError(absl::StrFormat(
          "query: model %s is a %s emulator: use %s", model->id(),
          KindName(model->kind()), sensors ? "--pose" : "--control")));
    }
    if (static_cast<int>(one_row.size()) != model->num_inputs()) {
      return Usage(absl::InvalidArgumentError(absl::StrFormat(
          "query: model %s takes %d obstructing vehicles (--obstacle), got %d",
          model->id(), (model->num_inputs() - 3) / 3,
          cli.obstacle_texts.size())));
    }
    inputs = Eigen::Map<const RowMatrixXd>(one_row.data(), 1, one_row.size());
  } else {
    auto table = ParseNumericCsv(csv_text, in_header);
    if (!table.ok()) return Usage(table.status());
    inputs = std::move(table->rows);
  }
  MatrixXd outputs, jac;
  absl::Status status = QueryRows(cli.flags, *stubs, *model, inputs,
                                  cli.jacobian, &outputs, &jac);
  if (!status.ok()) return Server(status);
  std::string text;
  if (cli.flags.json) {
    v1::QueryResponse response;
    for (Eigen::Index r = 0; r < outputs.rows(); ++r) {
      v1::Row* row = response.add_outputs();
      for (Eigen::Index c = 0; c < outputs.cols(); ++c) {
        row->add_values(outputs(r, c));
      }
      if (cli.jacobian) {
        v1::Row* j = response.add_jacobians();
        for (Eigen::Index c = 0; c < jac.cols(); ++c) j->add_values(jac(r, c));
      }
    }
    text = absl::StrCat(ToJson(response), "\n");
  } else {
    MatrixXd all(outputs.rows(),
                 outputs.cols() + (cli.jacobian ? jac.cols() : 0));
    all.leftCols(outputs.cols()) = outputs;
    if (cli.jacobian) all.rightCols(jac.cols()) = jac;
    text = FormatNumericCsv(QueryOutputHeader(*model, cli.jacobian), all);
  }
  status = WriteOutput(cli.output, text);
  return status.ok() ? 0 : Usage(status);
}

int RunExport(const RemoteCli& cli) {
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  v1::ExportModelRequest request;
  request.set_model_id(cli.id);
  v1::ExportModelResponse response;
  absl::Status status =
      Call(cli.flags, stubs->emulators.get(), &v1::Emulators::Stub::ExportModel,
           request, &response);
  if (!status.ok()) return Server(status);
  status = WriteOutput(cli.output, response.serialized());
  if (!status.ok()) return Usage(status);
  if (cli.output != "-") {
    std::cout << (cli.flags.json
                      ? ToJson(response.model())
                      : absl::StrCat("exported ", cli.id, " to ", cli.output))
              << "\n";
  }
  return 0;
}

int RunImport(const RemoteCli& cli) {
  auto text = ReadInput(cli.import_file);
  if (!text.ok()) return Usage(text.status());
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  v1::ImportModelRequest request;
  request.set_serialized(*text);
  request.set_display_name(cli.import_name);
  v1::Model model;
  absl::Status status =
      Call(cli.flags, stubs->emulators.get(), &v1::Emulators::Stub::ImportModel,
           request, &model);
  if (!status.ok()) return Server(status);
  std::cout << (cli.flags.json ? ToJson(model) : model.id()) << "\n";
  return 0;
}

int RunPlot(const RemoteCli& cli) {
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  std::vector<Curve> curves;
  for (const std::string& id : cli.plot_ids) {
    Curve curve;
    // The curve comes from WatchJob; for a running job this waits for it
    // to end.
    auto job = FollowJob(*stubs, id, WatchMode::kSilent, std::cerr, &curve);
    if (!job.ok()) return Server(job.status());
    curve.label = id;
    if (!job->request().preset().empty()) {
      absl::StrAppend(&curve.label, " (", job->request().preset(), ")");
    } else if (!job->display_name().empty()) {
      absl::StrAppend(&curve.label, " (", job->display_name(), ")");
    }
    curves.push_back(std::move(curve));
  }
  PlotOptions options;
  options.test_curves = !cli.plot_no_test;
  const absl::Status status =
      WriteOutput(cli.output, RenderCurvesSvg(curves, options));
  return status.ok() ? 0 : Usage(status);
}

VehicleGeometry VehicleFromModel(const v1::VehicleGeometry& p) {
  VehicleGeometry g;
  if (p.has_width()) g.width = p.width();
  if (p.has_dist_axle_rear()) g.dist_axle_rear = p.dist_axle_rear();
  if (p.has_dist_axle_front()) g.dist_axle_front = p.dist_axle_front();
  if (p.has_sensor_range()) g.sensor_range = p.sensor_range();
  if (p.has_right_sensors()) g.right_sensors = p.right_sensors();
  if (p.has_left_sensors()) g.left_sensors = p.left_sensors();
  if (p.has_front_sensors()) g.front_sensors = p.front_sensors();
  if (p.has_rear_sensors()) g.rear_sensors = p.rear_sensors();
  return g;
}

absl::StatusOr<Environment> EnvironmentFromModel(const v1::Model& model) {
  const v1::Environment& e = model.spec().environment();
  if (e.walls_size() > 0) {
    Environment env;
    env.name = e.name();
    for (const v1::Wall& w : e.walls()) {
      env.walls.push_back(Wall{{w.normal().x(), w.normal().y()}, w.offset()});
    }
    return env;
  }
  std::string name = e.name().empty() ? model.environment() : e.name();
  if (name.empty()) name = "straight";
  if (name == "open") return Environment{"open", {}};
  return NamedEnvironment(name,
                          e.has_wall_thickness() ? e.wall_thickness() : 0.5);
}

}  // namespace

namespace {

// "1h02m03s", "4m05s", "7.2s".
std::string Duration(double seconds) {
  if (seconds < 60) return absl::StrFormat("%.1fs", seconds);
  const int64_t total = static_cast<int64_t>(seconds);
  if (total < 3600) {
    return absl::StrFormat("%dm%02ds", total / 60, total % 60);
  }
  return absl::StrFormat("%dh%02dm%02ds", total / 3600, total / 60 % 60,
                         total % 60);
}

// "512 B", "1.5 KiB", "12.0 MiB".
std::string Bytes(int64_t bytes) {
  if (bytes < 1024) return absl::StrFormat("%d B", bytes);
  double value = static_cast<double>(bytes);
  const char* unit = "B";
  for (const char* next : {"KiB", "MiB", "GiB", "TiB"}) {
    if (value < 1024) break;
    value /= 1024;
    unit = next;
  }
  return absl::StrFormat("%.1f %s", value, unit);
}

}  // namespace

std::string FormatServerStatus(const v1::ServerStatusResponse& s) {
  const absl::Time start = absl::FromUnixSeconds(s.start_time().seconds());
  std::string out;
  absl::StrAppendFormat(&out, "%-8s %s\n", "version", s.version());
  absl::StrAppendFormat(
      &out, "%-8s %s (since %s)\n", "uptime", Duration(s.uptime_seconds()),
      absl::FormatTime("%Y-%m-%dT%H:%M:%SZ", start, absl::UTCTimeZone()));
  absl::StrAppendFormat(&out, "%-8s %d threads, %.1f%% busy over the last %s\n",
                        "pool", s.pool_threads(), 100.0 * s.pool_utilization(),
                        Duration(s.utilization_window_seconds()));
  absl::StrAppendFormat(&out, "%-8s %d running (max %d), %d queued (max %d)\n",
                        "jobs", s.running_jobs(), s.max_running_jobs(),
                        s.queued_jobs(), s.max_queued_jobs());
  absl::StrAppendFormat(&out, "%-8s %.4g cycles/s\n", "speed",
                        s.cycles_per_second());
  absl::StrAppendFormat(&out, "%-8s %d jobs (max %d), %d models, %s\n",
                        "store", s.stored_jobs(), s.max_stored_jobs(),
                        s.stored_models(), Bytes(s.store_bytes()));
  return out;
}

std::vector<std::string> QueryOutputHeader(const v1::Model& model,
                                           bool jacobian) {
  std::vector<std::string> header(model.output_names().begin(),
                                  model.output_names().end());
  if (jacobian) {
    for (const std::string& out : model.output_names()) {
      for (const std::string& in : model.input_names()) {
        header.push_back(absl::StrCat("d", out, "/d", in));
      }
    }
  }
  return header;
}

void AddRemoteCommands(CLI::App* app, RemoteCli* cli) {
  v1::TrainingOptions* o = cli->train_request.mutable_options();
  CLI::App* t = app->add_subcommand("train", "start a training job (server)");
  cli->train = t;
  t->add_option_function<std::string>(
      "--preset",
      [cli](const std::string& v) { cli->train_request.set_preset(v); },
      "preset of docs/model.md §8 (en1v4, en1v10, dyn1v1, ...)");
  t->add_option("--emulator", cli->train_emulator,
                "standard emulator (en1..en4, dyn1, en1_wide)");
  t->add_option_function<std::string>(
      "--name",
      [cli](const std::string& v) { cli->train_request.set_display_name(v); },
      "display name");
  t->add_option_function<int>(
      "--hidden", [o](int v) { o->set_hidden_units(v); },
      "hidden units (per hidden layer)");
  t->add_option_function<int>(
      "--layers", [o](int v) { o->set_hidden_layers(v); },
      "tanh hidden layers, 1-4 (above 1: batch, rprop or adam)");
  t->add_option("--encoding", cli->train_encoding,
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
  v1::EmulatorSpec* spec = &cli->custom_spec;
  bool* custom = &cli->use_custom_spec;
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
  t->add_flag("--watch", cli->train_watch, "show live progress until it ends");
  t->add_flag("--wait", cli->train_wait, "block until the job ends");
  AddRemoteFlags(t, &cli->flags);

  cli->jobs = app->add_subcommand("jobs", "list training jobs (server)");
  cli->jobs->add_option("--state", cli->jobs_state, "only jobs in this state")
      ->check(CLI::IsMember({"queued", "running", "succeeded", "stopped",
                             "failed", "interrupted"}));
  cli->jobs->add_option("--limit", cli->list_limit, "at most this many")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  AddRemoteFlags(cli->jobs, &cli->flags);

  struct IdCommand {
    CLI::App** slot;
    const char* name;
    const char* help;
  };
  for (const IdCommand& c :
       {IdCommand{&cli->job, "job", "show a job (server)"},
        IdCommand{&cli->watch, "watch", "follow a job's progress (server)"},
        IdCommand{&cli->stop, "stop", "stop a job (server)"},
        IdCommand{&cli->resume, "resume",
                  "continue an INTERRUPTED job from its last checkpoint "
                  "(server)"},
        IdCommand{&cli->model, "model", "show a model (server)"},
        IdCommand{&cli->query, "query", "evaluate a model (server)"},
        IdCommand{&cli->export_cmd, "export",
                  "write a model's portable text (server)"}}) {
    CLI::App* sub = app->add_subcommand(c.name, c.help);
    *c.slot = sub;
    sub->add_option("id", cli->id, "job or model id")->required();
    AddRemoteFlags(sub, &cli->flags);
  }
  cli->query->add_option("--pose", cli->pose_text, "main vehicle x,y,theta");
  cli->query->add_option("--obstacle", cli->obstacle_texts,
                         "obstructing vehicle x,y,theta (repeatable)");
  cli->query->add_option("--control", cli->control_text,
                         "dynamics control go,turn,angle");
  cli->query->add_option("--input,-i", cli->input,
                         "CSV of inputs (header as `roboemu simulate`), - "
                         "for stdin");
  cli->query->add_option("--output,-o", cli->output, "output, - for stdout")
      ->capture_default_str();
  cli->query->add_flag("--jacobian", cli->jacobian,
                       "add d output / d input columns");
  cli->export_cmd->add_option("--output,-o", cli->output, "file, - for stdout")
      ->capture_default_str();

  cli->status = app->add_subcommand(
      "status", "the server's version, uptime, load and store (server)");
  AddRemoteFlags(cli->status, &cli->flags);

  cli->models = app->add_subcommand("models", "list models (server)");
  cli->models->add_option("--limit", cli->list_limit, "at most this many")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  AddRemoteFlags(cli->models, &cli->flags);

  cli->import_cmd =
      app->add_subcommand("import", "add a model from exported text (server)");
  cli->import_cmd->add_option("file", cli->import_file, "file, - for stdin")
      ->required();
  cli->import_cmd->add_option("--name", cli->import_name, "display name");
  AddRemoteFlags(cli->import_cmd, &cli->flags);

  cli->plot = app->add_subcommand(
      "plot", "several jobs' error curves as one SVG chart (server)");
  cli->plot->add_option("ids", cli->plot_ids, "job ids")->required();
  cli->plot->add_option("--output,-o", cli->output, "SVG file, - for stdout")
      ->required();
  cli->plot->add_flag("--no-test", cli->plot_no_test, "train curves only");
  AddRemoteFlags(cli->plot, &cli->flags);
}

void AddRemoteRenderFlags(CLI::App* render, RemoteCli* cli) {
  render->add_option("--model", cli->render_model,
                     "draw this model's readings beside the emulator's "
                     "(server; the environment is the model's)");
  AddRemoteFlags(render, &cli->flags);
}

std::optional<int> RunRemoteCommand(RemoteCli& cli) {
  if (cli.train != nullptr && cli.train->parsed()) return RunTrain(cli);
  if (cli.jobs != nullptr && cli.jobs->parsed()) return RunJobs(cli);
  if (cli.job != nullptr && cli.job->parsed()) return RunJob(cli, false);
  if (cli.stop != nullptr && cli.stop->parsed()) return RunJob(cli, true);
  if (cli.watch != nullptr && cli.watch->parsed()) return RunWatch(cli);
  if (cli.resume != nullptr && cli.resume->parsed()) return RunResume(cli);
  if (cli.status != nullptr && cli.status->parsed()) return RunStatus(cli);
  if (cli.models != nullptr && cli.models->parsed()) return RunModels(cli);
  if (cli.model != nullptr && cli.model->parsed()) return RunModel(cli);
  if (cli.query != nullptr && cli.query->parsed()) return RunQuery(cli);
  if (cli.export_cmd != nullptr && cli.export_cmd->parsed()) {
    return RunExport(cli);
  }
  if (cli.import_cmd != nullptr && cli.import_cmd->parsed()) {
    return RunImport(cli);
  }
  if (cli.plot != nullptr && cli.plot->parsed()) return RunPlot(cli);
  return std::nullopt;
}

int RunRemoteRender(const RemoteCli& cli, const std::string& pose_text,
                    const std::vector<std::string>& obstacle_texts,
                    const std::string& output) {
  auto pose = ParsePose(pose_text, "--pose");
  if (!pose.ok()) return Usage(pose.status());
  std::vector<Pose> obstacles;
  std::vector<double> row = {pose->x, pose->y, pose->theta};
  for (const std::string& text : obstacle_texts) {
    auto o = ParsePose(text, "--obstacle");
    if (!o.ok()) return Usage(o.status());
    obstacles.push_back(*o);
    row.insert(row.end(), {o->x, o->y, o->theta});
  }
  auto stubs = Open(cli.flags);
  if (!stubs.ok()) return Server(stubs.status());
  auto model = GetModel(cli.flags, *stubs, cli.render_model);
  if (!model.ok()) return Server(model.status());
  if (model->kind() != v1::EMULATOR_KIND_SENSORS) {
    return Usage(absl::InvalidArgumentError(absl::StrFormat(
        "render --model: model %s is not a sensors emulator", model->id())));
  }
  if (static_cast<int>(row.size()) != model->num_inputs()) {
    return Usage(absl::InvalidArgumentError(absl::StrFormat(
        "render --model: model %s takes %d obstructing vehicles, got %d",
        model->id(), (model->num_inputs() - 3) / 3, obstacles.size())));
  }
  const VehicleGeometry g = VehicleFromModel(model->spec().vehicle());
  auto env = EnvironmentFromModel(*model);
  if (!env.ok()) return Server(env.status());
  auto sensors = SensorModel::Create(g, *env);
  if (!sensors.ok()) return Server(sensors.status());
  if (sensors->num_sensors() != model->num_outputs()) {
    return Server(absl::InternalError(
        "model outputs do not match its vehicle's sensors"));
  }
  std::vector<double> truth(sensors->num_sensors());
  sensors->ComputeReadings(*pose, obstacles, absl::MakeSpan(truth));
  MatrixXd outputs, jac;
  absl::Status status =
      QueryRows(cli.flags, *stubs, *model,
                Eigen::Map<const RowMatrixXd>(row.data(), 1, row.size()), false,
                &outputs, &jac);
  if (!status.ok()) return Server(status);

  double lo_x = pose->x, hi_x = lo_x, lo_y = pose->y, hi_y = lo_y;
  auto include = [&](Vec2 p) {
    lo_x = std::min(lo_x, p.x);
    hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y);
    hi_y = std::max(hi_y, p.y);
  };
  std::vector<Pose> all = obstacles;
  all.push_back(*pose);
  for (const Pose& p : all) {
    Vec2 c[4];
    VehicleCorners(g, p, c);
    for (const Vec2& q : c) include(q);
  }
  for (const Sensor& s : sensors->sensors()) {
    include(BodyToWorld(*pose, s.position) +
            g.sensor_range * BodyDirectionToWorld(*pose, s.direction));
  }
  const double margin = 0.5 + 0.05 * std::max(hi_x - lo_x, hi_y - lo_y);
  lo_x -= margin;
  hi_x += margin;
  lo_y -= margin;
  hi_y += margin + 0.9;  // legend
  SvgWriter svg(lo_x, lo_y, hi_x, hi_y, 900);
  DrawWalls(&svg, *env, lo_x, lo_y, hi_x, hi_y);
  svg.BeginGroup("vehicles");
  for (size_t i = 0; i <= obstacles.size(); ++i) {
    const bool main = i == obstacles.size();
    const Pose& p = main ? *pose : obstacles[i];
    DrawVehicle(&svg, g, p, main ? "#7fb3e6" : "#f2c26b",
                main ? absl::StrFormat("main vehicle at (%g, %g, %g)", p.x, p.y,
                                       p.theta)
                     : absl::StrFormat("obstacle %d at (%g, %g, %g)", i + 1,
                                       p.x, p.y, p.theta));
  }
  svg.EndGroup();
  svg.BeginGroup("beams");
  for (int i = 0; i < sensors->num_sensors(); ++i) {
    const Sensor& s = sensors->sensors()[i];
    const Vec2 p = BodyToWorld(*pose, s.position);
    const Vec2 u = BodyDirectionToWorld(*pose, s.direction);
    const double m = outputs(0, i), e = truth[i];
    const std::string title = absl::StrFormat(
        "sensor %d: model %.6g, emulator %.6g, error %.3g", i, m, e, m - e);
    SvgStyle beam;
    beam.stroke = "#1f77b4";
    beam.stroke_width = 0.03;
    beam.css_class = "model-beam";
    svg.Line(p, p + m * u, beam, title);
    SvgStyle truth_line;
    truth_line.stroke = "#d62728";
    truth_line.stroke_width = 0.015;
    truth_line.dash = "0.06 0.05";
    truth_line.css_class = "emulator-beam";
    svg.Line(p, p + e * u, truth_line, title);
    SvgStyle marker;
    marker.stroke = "#d62728";
    marker.fill = "#d62728";
    marker.stroke_width = 0.01;
    marker.css_class = "emulator-reading";
    svg.Circle(p + e * u, 0.06, marker, title);
  }
  svg.EndGroup();
  svg.BeginGroup("legend");
  const Vec2 top{lo_x + 0.3, hi_y - 0.35};
  SvgStyle a;
  a.stroke = "#1f77b4";
  a.stroke_width = 0.05;
  svg.Line(top, top + Vec2{0.6, 0}, a);
  svg.Text(top + Vec2{0.8, -0.08},
           absl::StrCat("model ", model->id(), " (solid)"), 0.25);
  SvgStyle b;
  b.stroke = "#d62728";
  b.stroke_width = 0.02;
  b.dash = "0.06 0.05";
  const Vec2 second = top - Vec2{0, 0.35};
  svg.Line(second, second + Vec2{0.6, 0}, b);
  svg.Text(second + Vec2{0.8, -0.08},
           "analytical emulator (dashed, dot at the reading)", 0.25);
  svg.EndGroup();
  status = WriteOutput(output, svg.ToString());
  return status.ok() ? 0 : Usage(status);
}

}  // namespace roboemu::client

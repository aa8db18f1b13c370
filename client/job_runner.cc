#include "client/job_runner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "api/grpc_status.h"
#include "api/job_states.h"
#include "client/job_follower.h"
#include "client/progress_lines.h"

namespace roboemu::client {

absl::StatusOr<JobRunner> JobRunner::Open(const RemoteFlags& flags) {
  absl::StatusOr<Stubs> stubs = OpenStubs(flags);
  if (!stubs.ok()) return stubs.status();
  JobRunner runner;
  runner.flags_ = flags;
  runner.stubs_ = *std::move(stubs);
  return runner;
}

absl::StatusOr<JobRunner> JobRunner::OpenOrStartEmbedded(
    RemoteFlags flags, bool server_given, const std::string& binary,
    int threads, std::ostream& progress) {
  if (server_given) return Open(flags);
  absl::StatusOr<std::unique_ptr<EmbeddedServer>> server =
      EmbeddedServer::Start(binary, threads);
  if (!server.ok()) return server.status();
  flags.server = (*server)->address();
  progress << "embedded server on " << flags.server << "\n";
  absl::StatusOr<JobRunner> runner = Open(flags);
  if (runner.ok()) runner->embedded_ = *std::move(server);
  return runner;
}

absl::StatusOr<std::vector<JobOutcome>> JobRunner::Run(
    const std::vector<JobSpec>& jobs, bool export_models,
    std::ostream& progress) {
  std::vector<std::string> ids;
  for (const JobSpec& spec : jobs) {
    v1::StartJobResponse started;
    absl::Status status =
        Call(flags_, stubs_.trainer.get(), &v1::Trainer::Stub::StartJob,
             spec.request, &started);
    if (!status.ok()) {
      return absl::Status(
          status.code(),
          absl::StrCat("starting job ", spec.label, ": ", status.message()));
    }
    ids.push_back(started.job_id());
  }
  progress << "submitted " << ids.size() << " jobs\n" << std::flush;
  std::vector<JobOutcome> outcomes;
  for (size_t i = 0; i < jobs.size(); ++i) {
    absl::StatusOr<JobOutcome> outcome =
        Follow(jobs[i], ids[i], export_models, progress);
    if (!outcome.ok()) return outcome.status();
    outcomes.push_back(*std::move(outcome));
  }
  return outcomes;
}

absl::StatusOr<JobOutcome> JobRunner::Follow(const JobSpec& spec,
                                             const std::string& job_id,
                                             bool export_models,
                                             std::ostream& progress) {
  JobOutcome outcome;
  outcome.label = spec.label;
  {
    // A line per point would be a line per cycle: at most one a second.
    WatchPrinter::Options watch;
    watch.mode = WatchMode::kPlain;
    watch.out = &progress;
    watch.clock = clock_;
    watch.summary = false;
    watch.line = [&spec](const v1::CurvePoint& p) {
      return absl::StrFormat("[%s] cycle %d  train %s  test %s  %.1fs",
                             spec.label, p.cycle(), Pct(p.train_rms_pct(), "%"),
                             Pct(p.test_rms_pct(), "%"), p.elapsed_seconds());
    };
    WatchPrinter printer(std::move(watch));
    absl::StatusOr<v1::Job> final_job = FollowJob(stubs_, job_id, &printer);
    if (!final_job.ok()) return final_job.status();
    outcome.curve = printer.curve();
    outcome.curve.label = spec.label;
  }
  // The final state as GetJob reports it (what the report must agree with).
  v1::GetJobRequest get;
  get.set_job_id(job_id);
  absl::Status status = Call(flags_, stubs_.trainer.get(),
                             &v1::Trainer::Stub::GetJob, get, &outcome.job);
  if (!status.ok()) return status;
  if (!api::IsTerminal(outcome.job.state())) {
    return absl::InternalError(
        absl::StrCat("job ", job_id, " (", spec.label, ") still unfinished"));
  }
  if (outcome.job.state() == v1::JOB_STATE_FAILED ||
      outcome.job.state() == v1::JOB_STATE_INTERRUPTED) {
    return absl::InternalError(absl::StrCat("job ", job_id, " (", spec.label,
                                            ") failed: ", outcome.job.error()));
  }
  progress << absl::StrFormat(
                  "[%s] done: job %s, %d cycles, train %s, test %s, %.1fs\n",
                  spec.label, job_id, outcome.job.cycles(),
                  Pct(outcome.job.train_rms_pct(), "%"),
                  Pct(outcome.job.test_rms_pct(), "%"),
                  outcome.job.elapsed_seconds())
           << std::flush;
  if (outcome.job.model_id().empty()) return outcome;
  absl::StatusOr<v1::Model> model =
      GetModel(flags_, stubs_, outcome.job.model_id());
  if (!model.ok()) return model.status();
  outcome.model = *std::move(model);
  if (export_models) {
    v1::ExportModelRequest export_request;
    export_request.set_model_id(outcome.job.model_id());
    v1::ExportModelResponse exported;
    status = Call(flags_, stubs_.emulators.get(),
                  &v1::Emulators::Stub::ExportModel, export_request, &exported);
    if (!status.ok()) return status;
    outcome.serialized = exported.serialized();
  }
  return outcome;
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double at = q * (values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(at));
  const size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (at - lo) * (values[hi] - values[lo]);
}

}  // namespace roboemu::client

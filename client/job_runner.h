// Runs batches of training jobs for `reproduce` and `sweep`: submits them
// all (the server queues and schedules them), follows each one's curve with
// a progress line per report, and fetches the trained model and its
// portable text. Also the embedded server those commands start when no
// --server is given.
#ifndef ROBOEMU_CLIENT_JOB_RUNNER_H_
#define ROBOEMU_CLIENT_JOB_RUNNER_H_

#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "client/connection.h"
#include "client/embedded_server.h"
#include "client/progress_throttle.h"
#include "client/stubs.h"
#include "client/terminal_chart.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"

namespace roboemu::client {

// One job to run: the request and a short label for progress lines.
struct JobSpec {
  std::string label;
  v1::StartJobRequest request;
};

// A finished job as the server reports it.
struct JobOutcome {
  std::string label;
  v1::Job job;             // GetJob after the end
  Curve curve;             // every recorded point
  v1::Model model;         // empty when no model was published
  std::string serialized;  // ExportModel text; empty without a model
};

// The stubs of one connection. Not thread-safe.
class JobRunner {
 public:
  static absl::StatusOr<JobRunner> Open(const RemoteFlags& flags);
  // Open(flags) when `server_given` (--server was on the command line),
  // else starts an EmbeddedServer from `binary` with `threads` compute
  // threads, says so on `progress`, and connects to it; the server lives
  // as long as the runner.
  static absl::StatusOr<JobRunner> OpenOrStartEmbedded(
      RemoteFlags flags, bool server_given, const std::string& binary,
      int threads, std::ostream& progress);

  // Submits every job, then follows them in order, printing to `progress`
  // "[label] cycle N  train X%  test Y%  Zs" for a job's first curve point,
  // then at most one a second, and its last, and a summary per job. Fetches the
  // model (and with `export_models` its text) of each. A failed StartJob or
  // watch is returned at once; a job that ends FAILED or INTERRUPTED is an
  // Internal error naming it.
  absl::StatusOr<std::vector<JobOutcome>> Run(const std::vector<JobSpec>& jobs,
                                              bool export_models,
                                              std::ostream& progress);

  // Paces the progress lines: absl::Now unless set (tests pass a fake).
  void set_clock(Clock clock) { clock_ = std::move(clock); }

 private:
  JobRunner() = default;
  absl::StatusOr<JobOutcome> Follow(const JobSpec& spec,
                                    const std::string& job_id,
                                    bool export_models, std::ostream& progress);

  // Declared first so it outlives the channel; null with --server.
  std::shared_ptr<EmbeddedServer> embedded_;
  RemoteFlags flags_;
  Stubs stubs_;
  Clock clock_ = absl::Now;
};

// Statistics used by the reports. Quantile: linear interpolation between
// order statistics (q in [0, 1]); NaN for an empty sample.
double Quantile(std::vector<double> values, double q);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_JOB_RUNNER_H_

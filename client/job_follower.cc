#include "client/job_follower.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "api/grpc_status.h"
#include "client/progress_lines.h"

namespace roboemu::client {
namespace {

int TerminalColumns() {
  winsize ws{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 20) {
    return ws.ws_col;
  }
  return 80;
}

void AppendPoint(const v1::CurvePoint& p, Curve* curve) {
  curve->cycle.push_back(static_cast<double>(p.cycle()));
  curve->train_rms_pct.push_back(p.train_rms_pct());
  curve->test_rms_pct.push_back(p.test_rms_pct());
}

}  // namespace

WatchMode InteractiveMode(bool json) {
  if (json) return WatchMode::kPlain;
  return isatty(STDOUT_FILENO) ? WatchMode::kLive : WatchMode::kPlain;
}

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
  if (!status.ok()) return api::FromGrpcStatus(status);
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

}  // namespace roboemu::client

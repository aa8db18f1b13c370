#include "client/job_follower.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "api/grpc_status.h"
#include "client/json_output.h"
#include "client/progress_lines.h"

namespace roboemu::client {
namespace {

TerminalChartOptions ChartOptions(int columns) {
  TerminalChartOptions chart;
  chart.width = columns;
  return chart;
}

}  // namespace

WatchMode InteractiveMode(bool json) {
  if (json) return WatchMode::kJson;
  return isatty(STDOUT_FILENO) ? WatchMode::kLive : WatchMode::kPlain;
}

int ChartColumns() {
  winsize ws{};
  const int columns =
      ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 20 ? ws.ws_col
                                                                   : 80;
  // Room for the axis labels beside the plot.
  return std::max(20, columns - 14);
}

WatchPrinter::WatchPrinter(Options options)
    : options_(std::move(options)),
      chart_(ChartOptions(options_.chart_columns)),
      throttle_(absl::Seconds(1), options_.clock) {}

WatchPrinter::Options WatchPrinter::ToStdout(WatchMode mode) {
  Options options;
  options.mode = mode;
  options.out = &std::cout;
  options.chart_columns = ChartColumns();
  return options;
}

void WatchPrinter::Start() { Redraw(true); }

void WatchPrinter::OnPoint(const v1::CurvePoint& p) {
  curve_.cycle.push_back(static_cast<double>(p.cycle()));
  curve_.train_rms_pct.push_back(p.train_rms_pct());
  curve_.test_rms_pct.push_back(p.test_rms_pct());
  if (options_.mode == WatchMode::kJson) {
    PrintLine(ToJson(p));
  } else if (options_.mode == WatchMode::kPlain) {
    if (std::optional<std::string> line = throttle_.Offer(options_.line(p))) {
      PrintLine(*line);
    }
  } else if (options_.mode == WatchMode::kLive) {
    last_line_ = options_.line(p);
    Redraw(false);
  }
}

void WatchPrinter::OnFinal(const v1::Job& job) {
  if (options_.mode == WatchMode::kJson) {
    PrintLine(ToJson(job));
  } else if (options_.mode == WatchMode::kPlain) {
    if (std::optional<std::string> line = throttle_.Finish()) PrintLine(*line);
    if (options_.summary) {
      PrintLine(
          absl::StrCat(RenderTerminalChart(curve_, chart_), JobSummary(job)));
    }
  } else if (options_.mode == WatchMode::kLive) {
    last_line_ = JobSummary(job);
    Redraw(true);
  }
}

void WatchPrinter::PrintLine(absl::string_view text) {
  *options_.out << text << "\n" << std::flush;
}

void WatchPrinter::Redraw(bool force) {
  if (options_.mode != WatchMode::kLive) return;
  const absl::Time now = options_.clock();
  if (!force && now - last_draw_ < absl::Milliseconds(100)) return;
  last_draw_ = now;
  const std::string text =
      absl::StrCat(last_line_, "\n", RenderTerminalChart(curve_, chart_));
  // ANSI: up over the last drawing, clear to the end of the screen.
  if (drawn_lines_ > 0) *options_.out << "\x1b[" << drawn_lines_ << "A\x1b[J";
  *options_.out << text << std::flush;
  drawn_lines_ = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

absl::StatusOr<v1::Job> FollowJob(const Stubs& stubs, const std::string& id,
                                  WatchPrinter* printer) {
  grpc::ClientContext context;
  v1::WatchJobRequest request;
  request.set_job_id(id);
  auto reader = stubs.trainer->WatchJob(&context, request);
  v1::WatchJobResponse event;
  std::optional<v1::Job> final_job;
  printer->Start();
  while (reader->Read(&event)) {
    if (event.has_point()) {
      printer->OnPoint(event.point());
    } else if (event.has_final_job()) {
      final_job = event.final_job();
    }
  }
  const grpc::Status status = reader->Finish();
  if (!status.ok()) return api::FromGrpcStatus(status);
  if (!final_job.has_value()) {
    return absl::UnavailableError("watch ended without the job's final state");
  }
  printer->OnFinal(*final_job);
  return *final_job;
}

}  // namespace roboemu::client

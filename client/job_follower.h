// Follows a job's curve over WatchJob until its final message, printing it
// as the points arrive (train --watch, watch) or only collecting it (plot).
#ifndef ROBOEMU_CLIENT_JOB_FOLLOWER_H_
#define ROBOEMU_CLIENT_JOB_FOLLOWER_H_

#include <functional>
#include <ostream>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "client/progress_lines.h"
#include "client/progress_throttle.h"
#include "client/stubs.h"
#include "client/terminal_chart.h"
#include "roboemu/v1/trainer.pb.h"

namespace roboemu::client {

// kSilent prints nothing; kPlain prints progress lines (for logs and
// pipes); kLive redraws a progress line and the chart in place (a
// terminal); kJson prints every point as one JSON object per line, then the
// final job as the last line.
enum class WatchMode { kSilent, kPlain, kLive, kJson };

// kJson with `json`; else kLive when stdout is a terminal, kPlain otherwise.
WatchMode InteractiveMode(bool json);

// Prints a job's curve as it arrives, in one of the WatchModes, and keeps
// it. Not thread-safe.
class WatchPrinter {
 public:
  struct Options {
    WatchMode mode = WatchMode::kSilent;
    // Where it prints; not owned, must outlive the printer. Unused when
    // kSilent.
    std::ostream* out = nullptr;
    // The time that paces kPlain lines and kLive redraws.
    Clock clock = absl::Now;
    // Columns of the terminal chart (kPlain, kLive).
    int chart_columns = 60;
    // The progress line of a point (kPlain, kLive).
    std::function<std::string(const v1::CurvePoint&)> line = ProgressLine;
    // kPlain: after the last line, the chart and the job's summary.
    bool summary = true;
  };

  explicit WatchPrinter(Options options);

  // Options printing to stdout in `mode`, the chart as wide as the
  // terminal.
  static Options ToStdout(WatchMode mode);

  // Before the first point: kLive draws "waiting for the first cycle".
  void Start();
  // One curve point: kPlain prints its progress line when it is the first
  // or at least a second after the last one printed; kLive redraws at most
  // ten times a second; kJson prints it.
  void OnPoint(const v1::CurvePoint& point);
  // The job in its final state: kPlain prints the last point's line if it
  // was held back, and with options.summary the chart and the summary; kLive
  // redraws with the summary; kJson prints the job.
  void OnFinal(const v1::Job& job);

  // Every point received so far.
  const Curve& curve() const { return curve_; }

 private:
  void PrintLine(absl::string_view text);
  void Redraw(bool force);

  // Constant after construction.
  const Options options_;
  const TerminalChartOptions chart_;

  Curve curve_;
  ProgressThrottle throttle_;
  std::string last_line_ = "waiting for the first cycle...";
  absl::Time last_draw_ = absl::InfinitePast();
  int drawn_lines_ = 0;
};

// Follows job `id` until its final message, passing every event to
// `printer` (not owned), and returns the job in its final state. No
// deadline: a watch lasts as long as the job. Errors: the watch's status
// (NOT_FOUND for an unknown id), Unavailable when the stream ends without
// the final job.
absl::StatusOr<v1::Job> FollowJob(const Stubs& stubs, const std::string& id,
                                  WatchPrinter* printer);

// The columns left for a chart on this process's terminal (80 when stdout
// is not one).
int ChartColumns();

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_JOB_FOLLOWER_H_

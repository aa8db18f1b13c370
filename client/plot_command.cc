#include "client/plot_command.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "client/command_error.h"
#include "client/curve_chart.h"
#include "client/file_io.h"
#include "client/job_follower.h"
#include "client/stubs.h"

namespace roboemu::client {

void AddPlotCommand(CLI::App* app, PlotCommandOptions* options) {
  options->command = AddRemoteCommand(
      app, "plot", "several jobs' error curves as one SVG chart (server)",
      &options->flags);
  options->command->add_option("ids", options->ids, "job ids")->required();
  options->command
      ->add_option("--output,-o", options->output, "SVG file, - for stdout")
      ->required();
  options->command->add_flag("--no-test", options->no_test,
                             "train curves only");
}

int RunPlotCommand(const PlotCommandOptions& options) {
  absl::StatusOr<Stubs> stubs = OpenStubs(options.flags);
  if (!stubs.ok()) return FailServer(options.flags.json, stubs.status());
  std::vector<Curve> curves;
  for (const std::string& id : options.ids) {
    // The curve comes from WatchJob; for a running job this waits for it
    // to end.
    WatchPrinter printer(WatchPrinter::Options{});
    absl::StatusOr<v1::Job> job = FollowJob(*stubs, id, &printer);
    if (!job.ok()) return FailServer(options.flags.json, job.status());
    Curve curve = printer.curve();
    curve.label = id;
    if (!job->request().preset().empty()) {
      absl::StrAppend(&curve.label, " (", job->request().preset(), ")");
    } else if (!job->display_name().empty()) {
      absl::StrAppend(&curve.label, " (", job->display_name(), ")");
    }
    curves.push_back(std::move(curve));
  }
  PlotOptions plot;
  plot.test_curves = !options.no_test;
  const absl::Status status =
      WriteOutput(options.output, RenderCurvesSvg(curves, plot));
  return status.ok() ? 0 : FailUsage(options.flags.json, status);
}

}  // namespace roboemu::client

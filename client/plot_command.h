// `roboemu plot ID...`: several jobs' error curves as one SVG chart (see
// RenderCurvesSvg).
#ifndef ROBOEMU_CLIENT_PLOT_COMMAND_H_
#define ROBOEMU_CLIENT_PLOT_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "client/connection.h"

namespace roboemu::client {

// Flag storage of `roboemu plot`; must outlive parsing and running.
struct PlotCommandOptions {
  RemoteFlags flags;
  std::vector<std::string> ids;  // the job ids
  std::string output;            // --output: SVG file, - for stdout
  bool no_test = false;          // --no-test: train curves only
  CLI::App* command = nullptr;   // set by AddPlotCommand
};

// Registers `plot ID...` and its flags on `app`, bound to `options`.
void AddPlotCommand(CLI::App* app, PlotCommandOptions* options);

// Fetches each job's curve (waiting for a running job to end) and writes
// the chart, each curve labelled "ID (preset or name)". Returns 0; 2 if
// the output cannot be written; 1 for an error of the server or the
// connection.
int RunPlotCommand(const PlotCommandOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_PLOT_COMMAND_H_

// The server-backed subcommands of `roboemu` (train, jobs, job, watch, stop,
// resume, status, models, model, query, export, import, plot, and
// `render --model`). Each
// takes --server, --json and --timeout; each Run returns the process exit
// status: 0 success, 2 usage error, 1 server or connection error (the
// gRPC status code and message are printed to stderr).
#ifndef ROBOEMU_CLIENT_REMOTE_COMMANDS_H_
#define ROBOEMU_CLIENT_REMOTE_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "client/connection.h"
#include "roboemu/v1/emulators.pb.h"
#include "roboemu/v1/trainer.pb.h"

namespace roboemu::client {

// Flag storage of every remote subcommand; filled by CLI11 while parsing.
// Must outlive parsing and running. Not thread-safe.
struct RemoteCli {
  RemoteFlags flags;

  // train: the request is built by the flag callbacks.
  v1::StartJobRequest train_request;
  v1::EmulatorSpec custom_spec;  // geometry flags, when any is given
  bool use_custom_spec = false;
  std::string train_emulator;
  std::string train_encoding;  // an encoding name; empty: the preset's
  bool train_watch = false;
  bool train_wait = false;

  // jobs / models
  std::string jobs_state;
  int list_limit = 50;

  // job, watch, stop, resume, model, query, export: the id argument.
  std::string id;
  // plot: job ids.
  std::vector<std::string> plot_ids;
  bool plot_no_test = false;

  // query
  std::string pose_text;
  std::vector<std::string> obstacle_texts;
  std::string control_text;
  std::string input;  // CSV path or "-"
  bool jacobian = false;

  // export / import / plot / query / render output, import input.
  std::string output = "-";
  std::string import_file;
  std::string import_name;

  // render --model
  std::string render_model;

  CLI::App* train = nullptr;
  CLI::App* jobs = nullptr;
  CLI::App* job = nullptr;
  CLI::App* watch = nullptr;
  CLI::App* stop = nullptr;
  CLI::App* resume = nullptr;
  CLI::App* status = nullptr;
  CLI::App* models = nullptr;
  CLI::App* model = nullptr;
  CLI::App* query = nullptr;
  CLI::App* export_cmd = nullptr;
  CLI::App* import_cmd = nullptr;
  CLI::App* plot = nullptr;
};

// Registers the remote subcommands on `app`, bound to `cli`.
void AddRemoteCommands(CLI::App* app, RemoteCli* cli);

// Adds --model, --server, --json and --timeout to the offline `render`
// subcommand: with --model it draws the model's readings beside the
// emulator's (see RunRemoteRender).
void AddRemoteRenderFlags(CLI::App* render, RemoteCli* cli);

// Runs the remote subcommand that was parsed; nullopt if none was.
std::optional<int> RunRemoteCommand(RemoteCli& cli);

// `render --model ID --pose x,y,theta [--obstacle ...] -o FILE`: the scene in
// the model's environment, the model's readings as solid beams and the
// analytical emulator's as markers, each with a <title>.
int RunRemoteRender(const RemoteCli& cli, const std::string& pose_text,
                    const std::vector<std::string>& obstacle_texts,
                    const std::string& output);

// `roboemu status`'s human-readable text: one "label  value" line each for
// version, uptime, pool, jobs, speed and store. Exposed for tests.
std::string FormatServerStatus(const v1::ServerStatusResponse& status);

// The query CSV: header = model.input_names(); output header =
// model.output_names() (+ d<out>/d<in> columns with jacobians). Exposed for
// tests.
std::vector<std::string> QueryOutputHeader(const v1::Model& model,
                                           bool jacobian);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_REMOTE_COMMANDS_H_

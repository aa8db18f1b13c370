// roboemu: the command-line client. This file only parses flags and
// dispatches; the commands live in roboemu_client_lib.
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "absl/status/status.h"
#include "client/health_command.h"
#include "client/model_flags.h"
#include "client/remote_commands.h"
#include "client/render_command.h"
#include "client/reproduce_command.h"
#include "client/simulate_command.h"
#include "client/sweep_command.h"

namespace {

using roboemu::client::ExitCode;

int Fail(const absl::Status& status) {
  std::cerr << "roboemu: " << status.message() << "\n";
  return ExitCode(status);
}

}  // namespace

int main(int argc, char** argv) {
  namespace client = roboemu::client;
  CLI::App app{"roboemu: emulators of mobile robots"};
  app.require_subcommand(1);

  client::SimulateOptions sim;
  CLI::App* simulate =
      app.add_subcommand("simulate", "run the analytical models over a CSV");
  simulate->require_subcommand(1);
  CLI::App* sensors =
      simulate->add_subcommand("sensors", "sensor readings (docs/model.md §4)");
  sensors->add_option("--env", sim.env, "environment")
      ->required()
      ->check(CLI::IsMember({"straight", "l_shape"}));
  sensors->add_option("--obstacles", sim.obstacles,
                      "obstructing vehicles per row")
      ->capture_default_str();
  client::AddGeometryFlags(sensors, &sim.model);
  CLI::App* dynamics =
      simulate->add_subcommand("dynamics", "movement vectors (docs/model.md §5)");
  client::AddDynamicsFlags(dynamics, &sim.model);
  for (CLI::App* sub : {sensors, dynamics}) {
    sub->add_option("--input,-i", sim.input, "input CSV, - for stdin")
        ->capture_default_str();
    sub->add_option("--output,-o", sim.output, "output CSV, - for stdout")
        ->capture_default_str();
  }

  client::RenderOptions render;
  std::string pose_text;
  std::vector<std::string> obstacle_texts;
  CLI::App* render_cmd =
      app.add_subcommand("render", "draw a scene and its beams as SVG");
  // --env is required unless --model (a remote render) is given.
  CLI::Option* render_env =
      render_cmd->add_option("--env", render.env, "environment")
          ->check(CLI::IsMember({"straight", "l_shape"}));
  render_cmd->add_option("--pose", pose_text, "main vehicle x,y,theta")
      ->required();
  render_cmd->add_option("--obstacle", obstacle_texts,
                         "obstructing vehicle x,y,theta (repeatable)");
  render_cmd->add_option("--output,-o", render.output, "SVG file, - for stdout")
      ->required();
  client::AddGeometryFlags(render_cmd, &render.model);

  // The server-backed subcommands (and render --model).
  client::RemoteCli remote;
  client::AddRemoteCommands(&app, &remote);
  client::AddRemoteRenderFlags(render_cmd, &remote);
  client::HealthOptions health;
  client::AddHealthCommand(&app, &health);
  client::ReproduceOptions reproduce;
  client::AddReproduceCommand(&app, &reproduce);
  client::SweepOptions sweep;
  client::AddSweepCommand(&app, &sweep);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  if (health.command->parsed()) return client::RunHealth(health);
  if (reproduce.command->parsed()) return client::RunReproduce(reproduce);
  if (sweep.command->parsed()) return client::RunSweep(sweep);
  if (std::optional<int> rc = client::RunRemoteCommand(remote)) return *rc;
  if (render_cmd->parsed() && !remote.render_model.empty()) {
    if (render_env->count() > 0) {
      std::cerr << "roboemu: render: --env and --model exclude each other "
                   "(the model's environment is drawn)\n";
      return 2;
    }
    return client::RunRemoteRender(remote, pose_text, obstacle_texts,
                                   render.output);
  }
  if (render_cmd->parsed() && render_env->count() == 0) {
    std::cerr << "roboemu: render: --env is required (or --model)\n";
    return 2;
  }

  if (sensors->parsed() || dynamics->parsed()) {
    absl::Status status = client::ResolveModelFlags(&sim.model);
    if (status.ok()) {
      status = sensors->parsed() ? client::RunSimulateSensors(sim)
                                 : client::RunSimulateDynamics(sim);
    }
    return status.ok() ? 0 : Fail(status);
  }
  if (render_cmd->parsed()) {
    absl::Status status = client::ResolveModelFlags(&render.model);
    if (!status.ok()) return Fail(status);
    auto pose = client::ParsePose(pose_text, "--pose");
    if (!pose.ok()) return Fail(pose.status());
    render.pose = *pose;
    for (const std::string& text : obstacle_texts) {
      auto obstacle = client::ParsePose(text, "--obstacle");
      if (!obstacle.ok()) return Fail(obstacle.status());
      render.obstacles.push_back(*obstacle);
    }
    status = client::RunRender(render);
    return status.ok() ? 0 : Fail(status);
  }
  return 2;
}

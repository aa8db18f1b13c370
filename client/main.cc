// roboemu: the command-line client. This file only builds the app and
// dispatches; the commands live in roboemu_client_lib.
#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "client/command_error.h"
#include "client/delete_command.h"
#include "client/evaluate_command.h"
#include "client/export_command.h"
#include "client/health_command.h"
#include "client/id_commands.h"
#include "client/import_command.h"
#include "client/jobs_command.h"
#include "client/model_command.h"
#include "client/models_command.h"
#include "client/plot_command.h"
#include "client/query_command.h"
#include "client/render_command.h"
#include "client/reproduce_command.h"
#include "client/rollout_command.h"
#include "client/simulate_command.h"
#include "client/status_command.h"
#include "client/sweep_command.h"
#include "client/train_command.h"
#include "client/train_controller_command.h"
#include "core/base/process_tuning.h"

int main(int argc, char** argv) {
  roboemu::TuneProcess();
  namespace client = roboemu::client;
  CLI::App app{"roboemu: emulators of mobile robots"};
  app.require_subcommand(1);

  // Each command's flag storage; Add*Command binds the flags to it.
  client::SimulateCommandOptions simulate;
  client::RenderCommandOptions render;
  client::TrainOptions train;
  client::JobsOptions jobs;
  client::IdCommandOptions job;
  client::IdCommandOptions watch;
  client::IdCommandOptions stop;
  client::IdCommandOptions resume;
  client::StatusOptions status;
  client::ModelsOptions models;
  client::ModelOptions model;
  client::QueryOptions query;
  client::ExportOptions export_model;
  client::ImportOptions import_model;
  client::PlotCommandOptions plot;
  client::DeleteOptions delete_options;
  client::HealthOptions health;
  client::ReproduceOptions reproduce;
  client::SweepOptions sweep;
  client::TrainControllerOptions train_controller;
  client::EvaluateOptions evaluate;
  client::RolloutOptions rollout;
  client::AddSimulateCommand(&app, &simulate);
  client::AddRenderCommand(&app, &render);
  client::AddTrainCommand(&app, &train);
  client::AddJobsCommand(&app, &jobs);
  client::AddJobCommand(&app, &job);
  client::AddWatchCommand(&app, &watch);
  client::AddStopCommand(&app, &stop);
  client::AddResumeCommand(&app, &resume);
  client::AddStatusCommand(&app, &status);
  client::AddModelsCommand(&app, &models);
  client::AddModelCommand(&app, &model);
  client::AddQueryCommand(&app, &query);
  client::AddExportCommand(&app, &export_model);
  client::AddImportCommand(&app, &import_model);
  client::AddPlotCommand(&app, &plot);
  client::AddDeleteCommand(&app, &delete_options);
  client::AddHealthCommand(&app, &health);
  client::AddReproduceCommand(&app, &reproduce);
  client::AddSweepCommand(&app, &sweep);
  client::AddTrainControllerCommand(&app, &train_controller);
  client::AddEvaluateCommand(&app, &evaluate);
  client::AddRolloutCommand(&app, &rollout);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (app.exit(e) == 0) return 0;  // --help
    // The command's --json flag was not parsed, but the script asked.
    for (int i = 1; i < argc; ++i) {
      if (std::string(argv[i]) == "--json") {
        std::cout << client::ErrorJson(absl::InvalidArgumentError(e.what()))
                  << "\n";
        break;
      }
    }
    return 2;
  }

  const std::vector<std::pair<CLI::App*, std::function<int()>>> commands = {
      {simulate.command, [&] { return client::RunSimulateCommand(simulate); }},
      {render.command, [&] { return client::RunRenderCommand(render); }},
      {train.command, [&] { return client::RunTrainCommand(train); }},
      {jobs.command, [&] { return client::RunJobsCommand(jobs); }},
      {job.command, [&] { return client::RunJobCommand(job); }},
      {watch.command, [&] { return client::RunWatchCommand(watch); }},
      {stop.command, [&] { return client::RunStopCommand(stop); }},
      {resume.command, [&] { return client::RunResumeCommand(resume); }},
      {status.command, [&] { return client::RunStatusCommand(status); }},
      {models.command, [&] { return client::RunModelsCommand(models); }},
      {model.command, [&] { return client::RunModelCommand(model); }},
      {query.command, [&] { return client::RunQueryCommand(query); }},
      {export_model.command,
       [&] { return client::RunExportCommand(export_model); }},
      {import_model.command,
       [&] { return client::RunImportCommand(import_model); }},
      {plot.command, [&] { return client::RunPlotCommand(plot); }},
      {delete_options.command,
       [&] { return client::RunDeleteCommand(delete_options); }},
      {health.command, [&] { return client::RunHealthCommand(health); }},
      {reproduce.command,
       [&] { return client::RunReproduceCommand(reproduce); }},
      {sweep.command, [&] { return client::RunSweepCommand(sweep); }},
      {train_controller.command,
       [&] { return client::RunTrainControllerCommand(train_controller); }},
      {evaluate.command, [&] { return client::RunEvaluateCommand(evaluate); }},
      {rollout.command, [&] { return client::RunRolloutCommand(rollout); }},
  };
  for (const auto& [command, run] : commands) {
    if (command->parsed()) return run();
  }
  return 2;
}

// `roboemu job ID`: shows a job: its state, errors and model.
#ifndef ROBOEMU_CLIENT_JOB_COMMAND_H_
#define ROBOEMU_CLIENT_JOB_COMMAND_H_

#include <CLI/CLI.hpp>

#include "client/connection.h"

namespace roboemu::client {

using JobOptions = IdCommandOptions;

// Registers `job ID` on `app`, bound to `options`.
void AddJobCommand(CLI::App* app, JobOptions* options);

// Prints the job (JSON with --json). Returns 0, or 1 for an error of the
// server (NOT_FOUND for an unknown id) or the connection.
int RunJobCommand(const JobOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_JOB_COMMAND_H_

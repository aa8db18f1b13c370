// `roboemu delete job ID` and `roboemu delete model ID`: removes a finished
// job and its curve (its model stays), or a model.
#ifndef ROBOEMU_CLIENT_DELETE_COMMAND_H_
#define ROBOEMU_CLIENT_DELETE_COMMAND_H_

#include <CLI/CLI.hpp>

#include "client/connection.h"

namespace roboemu::client {

// Flag storage of `roboemu delete`; must outlive parsing and running.
struct DeleteOptions {
  IdCommandOptions job;         // `delete job ID`
  IdCommandOptions model;       // `delete model ID`
  CLI::App* command = nullptr;  // set by AddDeleteCommand
};

// Registers `delete job ID` and `delete model ID` on `app`, bound to
// `options`.
void AddDeleteCommand(CLI::App* app, DeleteOptions* options);

// Deletes the job (DeleteJob) or the model (DeleteModel) and prints
// "deleted job ID" (with --json the request: {"job_id":"ID"}). Returns 0, or
// 1 for an error of the server (NOT_FOUND for an unknown id,
// FAILED_PRECONDITION for a job still queued or running) or the connection.
int RunDeleteCommand(const DeleteOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_DELETE_COMMAND_H_

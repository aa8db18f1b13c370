// `roboemu jobs`: lists the server's training jobs, newest first.
#ifndef ROBOEMU_CLIENT_JOBS_COMMAND_H_
#define ROBOEMU_CLIENT_JOBS_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>

#include "client/connection.h"

namespace roboemu::client {

// Flag storage of `roboemu jobs`; must outlive parsing and running.
struct JobsOptions {
  RemoteFlags flags;
  std::string state;  // --state: only jobs in this state (a JobStateName)
  int limit = 50;     // --limit: at most this many
  CLI::App* command = nullptr;  // set by AddJobsCommand
};

// Registers `jobs` and its flags on `app`, bound to `options`.
void AddJobsCommand(CLI::App* app, JobsOptions* options);

// Prints a table of the jobs (the ListJobsResponse with --json). Returns 0,
// or 1 for an error of the server or the connection.
int RunJobsCommand(const JobsOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_JOBS_COMMAND_H_

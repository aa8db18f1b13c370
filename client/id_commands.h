// The subcommands that name one job by its id, each in its own
// <name>_command.cc. They share IdCommandOptions: the remote flags and the
// positional id. Every Run... returns 0, or 1 for an error of the server
// (NOT_FOUND for an unknown id) or of the connection, printed as
// {"error":...} with --json.
#ifndef ROBOEMU_CLIENT_ID_COMMANDS_H_
#define ROBOEMU_CLIENT_ID_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <string>

#include "absl/status/statusor.h"
#include "client/command_error.h"
#include "client/connection.h"
#include "client/json_output.h"
#include "client/stubs.h"
#include "roboemu/v1/trainer.grpc.pb.h"

namespace roboemu::client {

// `roboemu job ID`: shows a job: its state, errors and model (JSON with
// --json).
void AddJobCommand(CLI::App* app, IdCommandOptions* options);
int RunJobCommand(const IdCommandOptions& options);

// `roboemu stop ID`: stops a job (a no-op for a finished one) and prints its
// summary (the job as JSON with --json).
void AddStopCommand(CLI::App* app, IdCommandOptions* options);
int RunStopCommand(const IdCommandOptions& options);

// `roboemu resume ID`: requeues an INTERRUPTED job from its last checkpoint
// and prints its summary (the job as JSON with --json). FAILED_PRECONDITION
// if the job is not INTERRUPTED or has no checkpoint.
void AddResumeCommand(CLI::App* app, IdCommandOptions* options);
int RunResumeCommand(const IdCommandOptions& options);

// What job, stop and resume share: calls the Trainer's `method` on the job
// options.id and prints the job it answers, `text(job)` or the job as JSON
// with --json.
template <typename Request, typename Text>
int CallJobAndPrint(const IdCommandOptions& options,
                    grpc::Status (v1::Trainer::Stub::*method)(
                        grpc::ClientContext*, const Request&, v1::Job*),
                    const Text& text) {
  Request request;
  request.set_job_id(options.id);
  const absl::StatusOr<v1::Job> job =
      ConnectAndCall(options.flags, &Stubs::trainer, method, request);
  if (!job.ok()) return FailServer(options.flags.json, job.status());
  return PrintReply(options.flags.json, *job, text(*job));
}

// `roboemu watch ID`: follows a job's error curve until it ends (see
// WatchPrinter): live on a terminal, else progress lines; with --json every
// curve point as it arrives and then the final job, one JSON object a line.
void AddWatchCommand(CLI::App* app, IdCommandOptions* options);
int RunWatchCommand(const IdCommandOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_ID_COMMANDS_H_

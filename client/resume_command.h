// `roboemu resume ID`: requeues an INTERRUPTED job from its last checkpoint.
#ifndef ROBOEMU_CLIENT_RESUME_COMMAND_H_
#define ROBOEMU_CLIENT_RESUME_COMMAND_H_

#include <CLI/CLI.hpp>

#include "client/connection.h"

namespace roboemu::client {

using ResumeOptions = IdCommandOptions;

// Registers `resume ID` on `app`, bound to `options`.
void AddResumeCommand(CLI::App* app, ResumeOptions* options);

// Resumes the job and prints its summary (the job as JSON with --json).
// Returns 0, or 1 for an error of the server (FAILED_PRECONDITION if the
// job is not INTERRUPTED or has no checkpoint) or the connection.
int RunResumeCommand(const ResumeOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_RESUME_COMMAND_H_

// `roboemu train`: starts a training job on the server from a preset or a
// standard emulator with option overrides; with --wait or --watch follows
// it to its end.
#ifndef ROBOEMU_CLIENT_TRAIN_COMMAND_H_
#define ROBOEMU_CLIENT_TRAIN_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>

#include "client/connection.h"
#include "roboemu/v1/trainer.pb.h"

namespace roboemu::client {

// Flag storage of `roboemu train`, filled by CLI11 while parsing; must
// outlive parsing and running. Not thread-safe.
struct TrainOptions {
  RemoteFlags flags;
  // The request, built by the flag callbacks.
  v1::StartJobRequest request;
  // The geometry flags' overrides of the base emulator, when any is given.
  v1::EmulatorSpec custom_spec;
  bool use_custom_spec = false;
  std::string emulator;  // --emulator: a standard emulator
  std::string encoding;  // --encoding: an encoding name; empty: the preset's
  bool watch = false;    // --watch: show progress until the job ends
  bool wait = false;     // --wait: block until the job ends
  CLI::App* command = nullptr;  // set by AddTrainCommand
};

// Registers `train` and its flags on `app`, bound to `options`.
void AddTrainCommand(CLI::App* app, TrainOptions* options);

// Starts the job; prints its id (the job with --json), or with --wait its
// summary (the job with --json), with --watch its progress as `watch`
// does. Returns 0; 2 for a usage error
// (neither --preset nor --emulator, an unknown preset or encoding); 1 for
// an error of the server, or a job that ends FAILED or INTERRUPTED.
int RunTrainCommand(const TrainOptions& options);

// Starts `request` and, with `watch` or `wait`, follows it as
// RunTrainCommand does (its output and exit codes).
int StartAndFollowJob(const RemoteFlags& flags,
                      const v1::StartJobRequest& request, bool watch,
                      bool wait);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_TRAIN_COMMAND_H_

#include "client/delete_command.h"

#include "absl/strings/str_cat.h"
#include "client/command_error.h"
#include "client/json_output.h"
#include "client/stubs.h"

namespace roboemu::client {

void AddDeleteCommand(CLI::App* app, DeleteOptions* options) {
  options->command =
      app->add_subcommand("delete", "delete a job or a model (server)");
  options->command->require_subcommand(1);
  AddIdCommand(options->command, "job",
               "delete a finished job and its curve; its model stays", "job id",
               &options->job);
  AddIdCommand(options->command, "model", "delete a model", "model id",
               &options->model);
}

namespace {

// One Delete RPC for `options.id`; prints "deleted WHAT ID" (the request
// with --json).
template <typename Stub, typename Req, typename Resp>
int Delete(const IdCommandOptions& options, std::unique_ptr<Stub> Stubs::*which,
           grpc::Status (Stub::*method)(grpc::ClientContext*, const Req&,
                                        Resp*),
           const Req& request, absl::string_view what) {
  const absl::StatusOr<Resp> deleted =
      ConnectAndCall(options.flags, which, method, request);
  if (!deleted.ok()) return FailServer(options.flags.json, deleted.status());
  return PrintReply(options.flags.json, request,
                    absl::StrCat("deleted ", what, " ", options.id));
}

}  // namespace

int RunDeleteCommand(const DeleteOptions& options) {
  if (options.job.command->parsed()) {
    v1::DeleteJobRequest request;
    request.set_job_id(options.job.id);
    return Delete(options.job, &Stubs::trainer, &v1::Trainer::Stub::DeleteJob,
                  request, "job");
  }
  v1::DeleteModelRequest request;
  request.set_model_id(options.model.id);
  return Delete(options.model, &Stubs::emulators,
                &v1::Emulators::Stub::DeleteModel, request, "model");
}

}  // namespace roboemu::client

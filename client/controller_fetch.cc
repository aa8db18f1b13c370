#include "client/controller_fetch.h"

#include "absl/strings/str_cat.h"
#include "client/stubs.h"

namespace roboemu::client {

absl::StatusOr<std::shared_ptr<const ControllerModel>> FetchController(
    const RemoteFlags& flags, const std::string& id, const std::string& flag) {
  v1::ExportModelRequest request;
  request.set_model_id(id);
  absl::StatusOr<v1::ExportModelResponse> exported = ConnectAndCall(
      flags, &Stubs::emulators, &v1::Emulators::Stub::ExportModel, request);
  if (!exported.ok()) return exported.status();
  if (!ControllerModel::IsControllerText(exported->serialized())) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, ": model ", id, " is not a controller"));
  }
  return ControllerModel::Parse(exported->serialized());
}

void AddControllerRunFlags(CLI::App* command, std::string* model,
                           std::string* task, int* scenes, uint64_t* seed,
                           int max_scenes) {
  command->add_option("model", *model, "controller model id")->required();
  command->add_option("--task", *task,
                      "follow_wall|pass (default: the model's)");
  command->add_option("--scenes", *scenes, "fresh start scenes")
      ->check(CLI::Range(1, max_scenes));
  command->add_option("--seed", *seed, "seed of the start scenes");
}

absl::StatusOr<Task> ControllerRunTask(const ControllerModel& model,
                                       const std::string& flag) {
  absl::StatusOr<Task> task = NamedTask(flag.empty() ? model.task() : flag);
  if (!task.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--task: must be follow_wall or pass, got \"", flag, "\""));
  }
  return task;
}

}  // namespace roboemu::client

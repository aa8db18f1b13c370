#include "client/controller_fetch.h"

#include "absl/strings/str_cat.h"
#include "client/model_fetch.h"

namespace roboemu::client {

absl::StatusOr<std::shared_ptr<const ControllerModel>> FetchController(
    const RemoteFlags& flags, const std::string& id, const std::string& flag) {
  absl::StatusOr<std::string> text = FetchModelText(flags, id);
  if (!text.ok()) return text.status();
  if (!ControllerModel::IsControllerText(*text)) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, ": model ", id, " is not a controller"));
  }
  return ControllerModel::Parse(*text);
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

#include "server/model_registry.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "api/model_conversions.h"
#include "api/text_fields.h"
#include "api/world_conversions.h"
#include "core/base/status_macros.h"
#include "core/controller/task.h"
#include "server/record_views.h"

namespace roboemu::server {

ModelRegistry::ModelRegistry(const Options& options, JobStore* store)
    : options_(options), store_(store) {}

absl::StatusOr<ModelRegistry::Loaded> ModelRegistry::Load(
    absl::string_view id) {
  {
    absl::MutexLock lock(&mu_);
    auto it = cache_.find(id);
    if (it != cache_.end()) return it->second;
  }
  // Load and parse outside the lock; two racing loaders parse the same text.
  ASSIGN_OR_RETURN(ModelRecord record, store_->GetModel(id));
  Loaded loaded;
  absl::Status parsed;
  if (ControllerModel::IsControllerText(record.emulator)) {
    absl::StatusOr<std::shared_ptr<const ControllerModel>> controller =
        ControllerModel::Parse(record.emulator);
    parsed = controller.status();
    if (controller.ok()) loaded.controller = *std::move(controller);
  } else {
    absl::StatusOr<std::shared_ptr<const TrainedEmulator>> emulator =
        TrainedEmulator::Parse(record.emulator);
    parsed = emulator.status();
    if (emulator.ok()) loaded.emulator = *std::move(emulator);
  }
  if (!parsed.ok()) {
    return absl::DataLossError(
        absl::StrCat("model ", id, ": stored model: ", parsed.message()));
  }
  absl::MutexLock lock(&mu_);
  CacheLocked(std::string(id), loaded);
  return loaded;
}

void ModelRegistry::CacheLocked(std::string id, Loaded loaded) {
  if (static_cast<int>(cache_.size()) >= options_.max_cached_models)
    cache_.clear();
  cache_[std::move(id)] = std::move(loaded);
}

absl::StatusOr<std::shared_ptr<const TrainedEmulator>> ModelRegistry::Get(
    absl::string_view id) {
  ASSIGN_OR_RETURN(Loaded loaded, Load(id));
  if (loaded.emulator == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("model ", id, " is a controller, not an emulator"));
  }
  return loaded.emulator;
}

absl::StatusOr<std::shared_ptr<const ControllerModel>>
ModelRegistry::GetController(absl::string_view id) {
  ASSIGN_OR_RETURN(Loaded loaded, Load(id));
  if (loaded.controller == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("model ", id, " is an emulator, not a controller"));
  }
  return loaded.controller;
}

absl::StatusOr<bool> ModelRegistry::IsController(absl::string_view id) {
  ASSIGN_OR_RETURN(Loaded loaded, Load(id));
  return loaded.controller != nullptr;
}

absl::StatusOr<v1::Model> ModelRegistry::GetMetadata(absl::string_view id) {
  ASSIGN_OR_RETURN(ModelRecord record, store_->GetModel(id));
  return ModelToProto(record);
}

absl::StatusOr<std::vector<v1::Model>> ModelRegistry::List(
    const ListCursor& after, int limit) {
  ASSIGN_OR_RETURN(std::vector<ModelRecord> records,
                   store_->ListModels(after, limit));
  std::vector<v1::Model> models;
  for (const ModelRecord& record : records) {
    ASSIGN_OR_RETURN(v1::Model model, ModelToProto(record));
    models.push_back(std::move(model));
  }
  return models;
}

absl::StatusOr<std::string> ModelRegistry::Export(absl::string_view id) {
  ASSIGN_OR_RETURN(ModelRecord record, store_->GetModel(id));
  return std::move(record.emulator);
}

absl::StatusOr<v1::Model> ModelRegistry::Import(
    absl::string_view text, absl::string_view display_name) {
  if (ControllerModel::IsControllerText(text)) {
    return ImportController(text, display_name);
  }
  ASSIGN_OR_RETURN(std::shared_ptr<const TrainedEmulator> emulator,
                   TrainedEmulator::Parse(text));
  // The text's names end up in every view of the model.
  const EmulatorSpec& spec = emulator->spec();
  RETURN_IF_ERROR(
      api::CheckText(spec.name, "serialized.name", api::kMaxNameBytes));
  RETURN_IF_ERROR(api::CheckText(spec.environment.name,
                                 "serialized.environment.name",
                                 api::kMaxNameBytes));
  if (spec.environment.walls.size() > static_cast<size_t>(api::kMaxWalls)) {
    return absl::InvalidArgumentError(
        absl::StrCat("serialized.environment.walls: at most ", api::kMaxWalls,
                     ", got ", spec.environment.walls.size()));
  }
  v1::Model metadata = api::DescribeEmulator(*emulator);
  std::string serialized = emulator->Serialize();
  return Store(std::move(metadata), display_name, std::move(serialized),
               Loaded{std::move(emulator), nullptr});
}

absl::StatusOr<v1::Model> ModelRegistry::ImportController(
    absl::string_view text, absl::string_view display_name) {
  ASSIGN_OR_RETURN(std::shared_ptr<const ControllerModel> controller,
                   ControllerModel::Parse(text));
  const absl::StatusOr<Task> task = NamedTask(controller->task());
  if (!task.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("serialized.task: ", task.status().message()));
  }
  v1::Model metadata =
      api::DescribeController(*controller, task->environment.name);
  std::string serialized = controller->Serialize();
  return Store(std::move(metadata), display_name, std::move(serialized),
               Loaded{nullptr, std::move(controller)});
}

absl::StatusOr<v1::Model> ModelRegistry::Store(v1::Model metadata,
                                               absl::string_view display_name,
                                               std::string text,
                                               Loaded loaded) {
  metadata.set_display_name(std::string(display_name));
  ModelRecord record;
  record.id = ids_.Next("model");
  record.create_time = absl::FromUnixMicros(absl::ToUnixMicros(absl::Now()));
  record.metadata = metadata.SerializeAsString();
  record.emulator = std::move(text);
  RETURN_IF_ERROR(store_->PutModel(record));
  {
    absl::MutexLock lock(&mu_);
    CacheLocked(record.id, std::move(loaded));
  }
  return ModelToProto(record);
}

absl::Status ModelRegistry::Delete(absl::string_view id) {
  RETURN_IF_ERROR(store_->DeleteModel(id));
  absl::MutexLock lock(&mu_);
  cache_.erase(id);
  return absl::OkStatus();
}

}  // namespace roboemu::server

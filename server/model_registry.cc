#include "server/model_registry.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "api/model_conversions.h"
#include "api/text_fields.h"
#include "api/world_conversions.h"
#include "core/base/status_macros.h"
#include "server/record_views.h"

namespace roboemu::server {

ModelRegistry::ModelRegistry(const Options& options, JobStore* store)
    : options_(options), store_(store) {}

absl::StatusOr<std::shared_ptr<const TrainedEmulator>> ModelRegistry::Get(
    absl::string_view id) {
  {
    absl::MutexLock lock(&mu_);
    auto it = cache_.find(id);
    if (it != cache_.end()) return it->second;
  }
  // Load and parse outside the lock; two racing loaders parse the same text.
  ASSIGN_OR_RETURN(ModelRecord record, store_->GetModel(id));
  absl::StatusOr<std::shared_ptr<const TrainedEmulator>> emulator =
      TrainedEmulator::Parse(record.emulator);
  if (!emulator.ok()) {
    return absl::DataLossError(absl::StrCat(
        "model ", id, ": stored emulator: ", emulator.status().message()));
  }
  absl::MutexLock lock(&mu_);
  if (static_cast<int>(cache_.size()) >= options_.max_cached_models)
    cache_.clear();
  auto [it, inserted] = cache_.emplace(std::string(id), *std::move(emulator));
  return it->second;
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
  metadata.set_display_name(std::string(display_name));
  ModelRecord record;
  record.id = ids_.Next("model");
  record.create_time = absl::FromUnixMicros(absl::ToUnixMicros(absl::Now()));
  record.metadata = metadata.SerializeAsString();
  record.emulator = emulator->Serialize();
  RETURN_IF_ERROR(store_->PutModel(record));
  {
    absl::MutexLock lock(&mu_);
    if (static_cast<int>(cache_.size()) >= options_.max_cached_models)
      cache_.clear();
    cache_[record.id] = std::move(emulator);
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

// Published models: metadata and emulators from the JobStore, the parsed
// emulators cached for queries.
#ifndef ROBOEMU_SERVER_MODEL_REGISTRY_H_
#define ROBOEMU_SERVER_MODEL_REGISTRY_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "core/controller/controller_model.h"
#include "core/emulator/trained_emulator.h"
#include "roboemu/v1/emulators.pb.h"
#include "server/id_generator.h"
#include "server/job_store.h"

namespace roboemu::server {

// Loads models lazily and caches them as immutable
// std::shared_ptr<const TrainedEmulator>, swapped under a short lock;
// queries run on the returned pointer outside it. Thread-safe.
class ModelRegistry {
 public:
  struct Options {
    // Parsed emulators kept in memory; beyond it the cache is cleared.
    int max_cached_models = 256;
  };

  // `store` is not owned and must outlive the registry.
  ModelRegistry(const Options& options, JobStore* store);

  // Returns the emulator of a model. NotFound if unknown, DataLoss if its
  // stored text is corrupt, InvalidArgument for a controller.
  absl::StatusOr<std::shared_ptr<const TrainedEmulator>> Get(
      absl::string_view id) ABSL_LOCKS_EXCLUDED(mu_);
  // Returns the controller of a model (kind controller). NotFound if
  // unknown, DataLoss if corrupt, InvalidArgument for an emulator.
  absl::StatusOr<std::shared_ptr<const ControllerModel>> GetController(
      absl::string_view id) ABSL_LOCKS_EXCLUDED(mu_);
  // A parsed model: exactly one of the two is set.
  struct Loaded {
    std::shared_ptr<const TrainedEmulator> emulator;
    std::shared_ptr<const ControllerModel> controller;
  };
  // The model of either kind, from the cache or freshly parsed. NotFound if
  // unknown, DataLoss if its stored text is corrupt.
  absl::StatusOr<Loaded> Load(absl::string_view id) ABSL_LOCKS_EXCLUDED(mu_);
  // Whether the model is a controller. NotFound if unknown, DataLoss if
  // corrupt.
  absl::StatusOr<bool> IsController(absl::string_view id)
      ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<v1::Model> GetMetadata(absl::string_view id);
  absl::StatusOr<std::vector<v1::Model>> List(const ListCursor& after,
                                              int limit);
  // Returns the stored TrainedEmulator or ControllerModel text.
  absl::StatusOr<std::string> Export(absl::string_view id);
  // Parses and stores a model, an emulator's or a controller's text
  // (DataLoss for corrupt text, InvalidArgument
  // for an invalid model, or one whose names break api/text_fields.h's rule
  // or with more than api::kMaxWalls walls, naming "serialized.name", ...);
  // returns its metadata.
  absl::StatusOr<v1::Model> Import(absl::string_view text,
                                   absl::string_view display_name);
  absl::Status Delete(absl::string_view id) ABSL_LOCKS_EXCLUDED(mu_);

 private:
  // Import of a ControllerModel text (docs/model.md §10).
  absl::StatusOr<v1::Model> ImportController(absl::string_view text,
                                             absl::string_view display_name);
  // Stores `text` as a new model with `metadata` and `display_name`, and
  // caches its parsed form `loaded`.
  absl::StatusOr<v1::Model> Store(v1::Model metadata,
                                  absl::string_view display_name,
                                  std::string text, Loaded loaded)
      ABSL_LOCKS_EXCLUDED(mu_);
  void CacheLocked(std::string id, Loaded loaded)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  // Constant after construction.
  const Options options_;
  JobStore* const store_;  // Not owned.
  IdGenerator ids_;

  absl::Mutex mu_;
  absl::flat_hash_map<std::string, Loaded> cache_ ABSL_GUARDED_BY(mu_);
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_MODEL_REGISTRY_H_

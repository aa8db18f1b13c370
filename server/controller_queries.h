// The controller paths of Emulators.Query and Simulator.Rollout: a stored
// controller (kind controller) answering docs/model.md §10's columns, and
// its closed-loop rollouts on the analytical models.
#ifndef ROBOEMU_SERVER_CONTROLLER_QUERIES_H_
#define ROBOEMU_SERVER_CONTROLLER_QUERIES_H_

#include <cstdint>

#include "absl/status/status.h"
#include "core/controller/controller_model.h"
#include "roboemu/v1/emulators.pb.h"
#include "roboemu/v1/simulator.pb.h"
#include "server/model_registry.h"

namespace roboemu::server {

// Most start scenes one Rollout may ask for.
inline constexpr int kMaxRolloutScenes = 10000;

// Answers a Query of `model` in the request's layout (packed with
// `row_count` rows, or nested): rows of r0..r33, lane_cos, lane_sin
// (physical units) -> steer, with d steer / d input rows when asked.
// InvalidArgument naming the field for a wrong width or a non-finite value.
absl::Status QueryController(const ControllerModel& model,
                             const v1::QueryRequest& request, int64_t row_count,
                             v1::QueryResponse* response);

// Rolls request.controller_model_id's controller out from request.scenes
// start scenes of the task (Rng(seed)) with the exact mapping and scores
// them. InvalidArgument naming the field (unknown task, scenes out of
// range, a model that is no controller or does not fit the task).
absl::Status RolloutController(ModelRegistry& models,
                               const v1::RolloutRequest& request,
                               v1::RolloutResponse* response);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_CONTROLLER_QUERIES_H_

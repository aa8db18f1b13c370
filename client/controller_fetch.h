// A stored controller brought to the client: ExportModel's text parsed, so
// that evaluations and rollouts run here, exactly as on the server.
#ifndef ROBOEMU_CLIENT_CONTROLLER_FETCH_H_
#define ROBOEMU_CLIENT_CONTROLLER_FETCH_H_

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "client/connection.h"
#include "core/controller/controller_model.h"
#include "core/controller/task.h"

namespace roboemu::client {

// Returns the controller model `id` of the server of `flags`. The server's
// error (NotFound for an unknown id), InvalidArgument "<flag>: model ... is
// not a controller" for an emulator, DataLoss for corrupt text.
absl::StatusOr<std::shared_ptr<const ControllerModel>> FetchController(
    const RemoteFlags& flags, const std::string& id, const std::string& flag);

// Registers the positional controller model id and --task, --scenes (at
// most `max_scenes`) and --seed on `command`.
void AddControllerRunFlags(CLI::App* command, std::string* model,
                           std::string* task, int* scenes, uint64_t* seed,
                           int max_scenes);

// The task named `flag` (--task), or the model's own when it is empty;
// InvalidArgument naming --task otherwise.
absl::StatusOr<Task> ControllerRunTask(const ControllerModel& model,
                                       const std::string& flag);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_CONTROLLER_FETCH_H_

// Stored models brought to the client: ExportModel's text, parsed here so
// that evaluations run locally, exactly as on the server.
#ifndef ROBOEMU_CLIENT_MODEL_FETCH_H_
#define ROBOEMU_CLIENT_MODEL_FETCH_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "client/connection.h"
#include "core/emulator/trained_emulator.h"

namespace roboemu::client {

// Returns ExportModel's text of the model `id` on the server of `flags`,
// or the server's error (NotFound for an unknown id).
absl::StatusOr<std::string> FetchModelText(const RemoteFlags& flags,
                                           const std::string& id);

// Returns the emulator model `id`. The server's error, InvalidArgument
// "<flag>: model ... is a controller, not an emulator" for a controller,
// DataLoss for corrupt text.
absl::StatusOr<std::shared_ptr<const TrainedEmulator>> FetchEmulator(
    const RemoteFlags& flags, const std::string& id, const std::string& flag);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_MODEL_FETCH_H_

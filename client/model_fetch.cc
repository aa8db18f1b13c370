#include "client/model_fetch.h"

#include "absl/strings/str_cat.h"
#include "client/stubs.h"
#include "core/controller/controller_model.h"

namespace roboemu::client {

absl::StatusOr<std::string> FetchModelText(const RemoteFlags& flags,
                                           const std::string& id) {
  v1::ExportModelRequest request;
  request.set_model_id(id);
  absl::StatusOr<v1::ExportModelResponse> exported = ConnectAndCall(
      flags, &Stubs::emulators, &v1::Emulators::Stub::ExportModel, request);
  if (!exported.ok()) return exported.status();
  return std::move(*exported->mutable_serialized());
}

absl::StatusOr<std::shared_ptr<const TrainedEmulator>> FetchEmulator(
    const RemoteFlags& flags, const std::string& id, const std::string& flag) {
  absl::StatusOr<std::string> text = FetchModelText(flags, id);
  if (!text.ok()) return text.status();
  if (ControllerModel::IsControllerText(*text)) {
    return absl::InvalidArgumentError(absl::StrCat(
        flag, ": model ", id, " is a controller, not an emulator"));
  }
  return TrainedEmulator::Parse(*text);
}

}  // namespace roboemu::client

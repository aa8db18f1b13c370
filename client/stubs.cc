#include "client/stubs.h"

namespace roboemu::client {

absl::StatusOr<Stubs> OpenStubs(const RemoteFlags& flags) {
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = Connect(flags);
  if (!channel.ok()) return channel.status();
  Stubs stubs;
  stubs.channel = *std::move(channel);
  stubs.trainer = v1::Trainer::NewStub(stubs.channel);
  stubs.emulators = v1::Emulators::NewStub(stubs.channel);
  return stubs;
}

absl::StatusOr<v1::Model> GetModel(const RemoteFlags& flags, const Stubs& stubs,
                                   const std::string& id) {
  v1::GetModelRequest request;
  request.set_model_id(id);
  v1::Model model;
  absl::Status status = Call(flags, stubs.emulators.get(),
                             &v1::Emulators::Stub::GetModel, request, &model);
  if (!status.ok()) return status;
  return model;
}

}  // namespace roboemu::client

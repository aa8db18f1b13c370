// The gRPC stubs of one connection to a roboemu-server and the unary call
// with the --timeout deadline that every server-backed subcommand makes.
#ifndef ROBOEMU_CLIENT_STUBS_H_
#define ROBOEMU_CLIENT_STUBS_H_

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "api/grpc_status.h"
#include "client/connection.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"

namespace roboemu::client {

// The stubs of one channel. The stubs are thread-safe (gRPC's); the struct
// is not meant to be shared while it is assigned.
struct Stubs {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::Trainer::Stub> trainer;
  std::unique_ptr<v1::Emulators::Stub> emulators;
};

// Connects to flags.server (see Connect) and makes the stubs.
absl::StatusOr<Stubs> OpenStubs(const RemoteFlags& flags);

// One unary call of `method` on `stub` with the flags' deadline.
template <typename Stub, typename Req, typename Resp>
absl::Status Call(const RemoteFlags& flags, Stub* stub,
                  grpc::Status (Stub::*method)(grpc::ClientContext*, const Req&,
                                               Resp*),
                  const Req& request, Resp* response) {
  grpc::ClientContext context;
  SetDeadline(flags, &context);
  return api::FromGrpcStatus((stub->*method)(&context, request, response));
}

// Connects (see OpenStubs) and makes one Call of `method` on the stub
// `which` of the connection; returns the response or the first error.
template <typename Stub, typename Req, typename Resp>
absl::StatusOr<Resp> ConnectAndCall(
    const RemoteFlags& flags, std::unique_ptr<Stub> Stubs::*which,
    grpc::Status (Stub::*method)(grpc::ClientContext*, const Req&, Resp*),
    const Req& request) {
  absl::StatusOr<Stubs> stubs = OpenStubs(flags);
  if (!stubs.ok()) return stubs.status();
  Resp response;
  absl::Status status =
      Call(flags, ((*stubs).*which).get(), method, request, &response);
  if (!status.ok()) return status;
  return response;
}

// GetModel(id) with the flags' deadline.
absl::StatusOr<v1::Model> GetModel(const RemoteFlags& flags, const Stubs& stubs,
                                   const std::string& id);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_STUBS_H_

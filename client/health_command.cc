#include "client/health_command.h"

#include <iostream>

#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "api/grpc_status.h"
#include "client/command_error.h"
#include "client/json_output.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace roboemu::client {

using ::grpc::health::v1::Health;
using ::grpc::health::v1::HealthCheckRequest;
using ::grpc::health::v1::HealthCheckResponse;

void AddHealthCommand(CLI::App* app, HealthOptions* options) {
  options->command = app->add_subcommand(
      "health",
      "check that a server is SERVING (grpc.health.v1); exit 0 if so");
  AddRemoteFlags(options->command, &options->flags);
  options->command->add_option("--service", options->service,
                               "service name to check (default: the server)");
}

int RunHealthCommand(const HealthOptions& options) {
  // A probe must answer within its own timeout: --timeout bounds the
  // connection and the call together.
  const absl::Time deadline =
      absl::Now() + absl::Seconds(options.flags.timeout_seconds);
  RemoteFlags flags = options.flags;
  flags.connect_seconds = flags.timeout_seconds;
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = Connect(flags);
  if (!channel.ok()) return FailServer(options.flags.json, channel.status());
  std::unique_ptr<Health::Stub> stub = Health::NewStub(*channel);
  HealthCheckRequest request;
  request.set_service(options.service);
  HealthCheckResponse response;
  grpc::ClientContext context;
  context.set_deadline(absl::ToChronoTime(deadline));
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok())
    return FailServer(options.flags.json, api::FromGrpcStatus(status));
  if (flags.json) {
    std::cout << ToJson(response) << "\n";
  } else {
    std::cout << HealthCheckResponse::ServingStatus_Name(response.status())
              << "\n";
  }
  return response.status() == HealthCheckResponse::SERVING ? 0 : 1;
}

}  // namespace roboemu::client

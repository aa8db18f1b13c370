#include "client/connection.h"

#include <chrono>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "google/protobuf/util/json_util.h"

namespace roboemu::client {

void AddRemoteFlags(CLI::App* app, RemoteFlags* flags) {
  app->add_option("--server", flags->server, "server address host:port")
      ->capture_default_str();
  app->add_flag("--json", flags->json, "print JSON (for scripts)");
  app->add_option("--timeout", flags->timeout_seconds,
                  "deadline of each request, seconds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

absl::StatusOr<std::shared_ptr<grpc::Channel>> Connect(
    const RemoteFlags& flags) {
  grpc::ChannelArguments args;
  // Batches of rows can exceed gRPC's 4 MB default.
  args.SetMaxReceiveMessageSize(256 << 20);
  args.SetMaxSendMessageSize(256 << 20);
  std::shared_ptr<grpc::Channel> channel = grpc::CreateCustomChannel(
      flags.server, grpc::InsecureChannelCredentials(), args);
  const absl::Time deadline =
      absl::Now() + absl::Seconds(flags.connect_seconds);
  if (!channel->WaitForConnected(absl::ToChronoTime(deadline))) {
    return absl::UnavailableError(
        absl::StrCat("cannot reach server at ", flags.server));
  }
  return channel;
}

void SetDeadline(const RemoteFlags& flags, grpc::ClientContext* context) {
  context->set_deadline(
      absl::ToChronoTime(absl::Now() + absl::Seconds(flags.timeout_seconds)));
}

absl::Status FromGrpc(const grpc::Status& status) {
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()),
                      status.error_message());
}

std::string StatusCodeName(absl::StatusCode code) {
  // absl's names are "NOT_FOUND" etc., as gRPC's.
  return absl::StatusCodeToString(code);
}

std::string ToJson(const google::protobuf::Message& message) {
  std::string out;
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  const auto status =
      google::protobuf::util::MessageToJsonString(message, &out, options);
  if (!status.ok()) return "{}";
  return out;
}

int ReportError(const CommandError& error) {
  std::cerr << "roboemu: " << StatusCodeName(error.status.code()) << ": "
            << error.status.message() << "\n";
  return error.usage ? 2 : 1;
}

}  // namespace roboemu::client

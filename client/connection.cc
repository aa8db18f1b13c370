#include "client/connection.h"

#include <chrono>
#include <cstdlib>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "api/flag_files.h"

namespace roboemu::client {

void AddRemoteFlags(CLI::App* app, RemoteFlags* flags) {
  app->add_option("--server", flags->server, "server address host:port")
      ->capture_default_str();
  app->add_flag("--json", flags->json, "print JSON (for scripts)");
  app->add_option("--timeout", flags->timeout_seconds,
                  "deadline of each request, seconds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--tls-ca", flags->tls_ca,
                  "PEM CA certificate(s): connect with TLS");
  app->add_option("--tls-server-name", flags->tls_server_name,
                  "name to expect in the server's certificate");
  app->add_option("--token-file", flags->token_file,
                  "bearer token file (default: env ROBOEMU_TOKEN)");
}

CLI::App* AddRemoteCommand(CLI::App* parent, const std::string& name,
                           const std::string& help, RemoteFlags* flags) {
  CLI::App* command = parent->add_subcommand(name, help);
  AddRemoteFlags(command, flags);
  return command;
}

void AddIdCommand(CLI::App* parent, const std::string& name,
                  const std::string& help, const std::string& id_help,
                  IdCommandOptions* options) {
  options->command = AddRemoteCommand(parent, name, help, &options->flags);
  options->command->add_option("id", options->id, id_help)->required();
}

absl::StatusOr<std::shared_ptr<grpc::Channel>> Connect(
    const RemoteFlags& flags) {
  grpc::ChannelArguments args;
  // Batches of rows can exceed gRPC's 4 MB default.
  args.SetMaxReceiveMessageSize(256 << 20);
  args.SetMaxSendMessageSize(256 << 20);
  std::string token;
  if (!flags.token_file.empty()) {
    absl::StatusOr<std::string> text =
        api::ReadFlagFile("--token-file", flags.token_file);
    if (!text.ok()) return text.status();
    token = std::string(absl::StripAsciiWhitespace(*text));
    if (token.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--token-file: ", flags.token_file, " is empty"));
    }
  } else if (const char* env = std::getenv("ROBOEMU_TOKEN");
             env != nullptr && *env != '\0') {
    token = env;
  }
  std::shared_ptr<grpc::ChannelCredentials> credentials =
      grpc::InsecureChannelCredentials();
  if (!flags.tls_ca.empty()) {
    absl::StatusOr<std::string> ca =
        api::ReadFlagFile("--tls-ca", flags.tls_ca);
    if (!ca.ok()) return ca.status();
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = *std::move(ca);
    credentials = grpc::SslCredentials(ssl);
    if (!flags.tls_server_name.empty()) {
      args.SetSslTargetNameOverride(flags.tls_server_name);
    }
    if (!token.empty()) {
      // Sends "authorization: Bearer <token>" with every call.
      credentials = grpc::CompositeChannelCredentials(
          credentials, grpc::AccessTokenCredentials(token));
    }
  } else if (!token.empty()) {
    // gRPC never sends call credentials over plaintext, and the server
    // accepts tokens only over TLS.
    return absl::InvalidArgumentError(
        "--token-file / ROBOEMU_TOKEN: a bearer token needs --tls-ca");
  }
  std::shared_ptr<grpc::Channel> channel =
      grpc::CreateCustomChannel(flags.server, credentials, args);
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

}  // namespace roboemu::client

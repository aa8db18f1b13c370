#include "server/auth.h"

#include <fstream>
#include <sstream>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "api/grpc_status.h"

namespace roboemu::server {
namespace {

constexpr absl::string_view kHealthPrefix = "/grpc.health.v1.Health/";

absl::StatusOr<std::string> ReadFile(const std::string& flag,
                                     const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, ": cannot read ", path));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The host part of "host:port", "[v6]:port" or "host".
absl::string_view Host(absl::string_view address) {
  if (absl::StartsWith(address, "[")) {
    const size_t end = address.find(']');
    return end == absl::string_view::npos ? address.substr(1)
                                          : address.substr(1, end - 1);
  }
  const size_t colon = address.rfind(':');
  return colon == absl::string_view::npos ? address : address.substr(0, colon);
}

}  // namespace

bool ConstantTimeEquals(absl::string_view a, absl::string_view b) {
  // Runs over the longer string, so the time depends on the lengths only.
  const size_t n = a.size() > b.size() ? a.size() : b.size();
  volatile unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff = diff | static_cast<unsigned char>(x ^ y);
  }
  return diff == 0;
}

bool IsLoopbackAddress(absl::string_view listen_address) {
  if (absl::StartsWith(listen_address, "unix:") ||
      absl::StartsWith(listen_address, "unix-abstract:")) {
    return true;
  }
  const absl::string_view host = Host(listen_address);
  if (absl::EqualsIgnoreCase(host, "localhost") || host == "::1") return true;
  // 127.0.0.0/8: four decimal octets, the first 127.
  std::vector<absl::string_view> octets = absl::StrSplit(host, '.');
  if (octets.size() != 4) return false;
  for (absl::string_view octet : octets) {
    int value = 0;
    if (!absl::SimpleAtoi(octet, &value) || value < 0 || value > 255) {
      return false;
    }
  }
  return octets[0] == "127";
}

absl::Status CheckSecurity(absl::string_view listen_address,
                           const SecurityOptions& options) {
  const bool tls = !options.tls_cert_path.empty();
  if (tls != !options.tls_key_path.empty()) {
    return absl::InvalidArgumentError(
        "tls_cert, tls_key: must be given together");
  }
  const bool has_token = !options.token.empty() || !options.tokens.empty();
  if (has_token && !tls) {
    return absl::InvalidArgumentError(
        "token_file / ROBOEMU_TOKEN: a bearer token needs TLS (--tls-cert "
        "and --tls-key); it would travel in plaintext");
  }
  if (listen_address.empty() || IsLoopbackAddress(listen_address) ||
      options.insecure) {
    return absl::OkStatus();
  }
  if (!tls || !has_token) {
    return absl::FailedPreconditionError(absl::StrCat(
        "listen: ", listen_address,
        " is not a loopback address; serving it needs TLS (--tls-cert, "
        "--tls-key) and a token (--token-file or ROBOEMU_TOKEN), or "
        "--insecure to serve it unprotected"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const SecurityOptions& options) {
  if (options.tls_cert_path.empty()) return grpc::InsecureServerCredentials();
  absl::StatusOr<std::string> cert =
      ReadFile("tls_cert", options.tls_cert_path);
  if (!cert.ok()) return cert.status();
  absl::StatusOr<std::string> key = ReadFile("tls_key", options.tls_key_path);
  if (!key.ok()) return key.status();
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back({*std::move(key), *std::move(cert)});
  std::shared_ptr<grpc::ServerCredentials> credentials =
      grpc::SslServerCredentials(ssl);
  TokenTable tokens = EffectiveTokens(options);
  if (!tokens.empty()) {
    credentials->SetAuthMetadataProcessor(
        std::make_shared<TokenAuthProcessor>(std::move(tokens)));
  }
  return credentials;
}

TokenTable EffectiveTokens(const SecurityOptions& options) {
  TokenTable tokens = options.tokens;
  // Refused when the file lists it too: it keeps the file's role.
  if (!options.token.empty()) {
    tokens.Add(options.token, Role::kAdmin).IgnoreError();
  }
  return tokens;
}

TokenAuthProcessor::TokenAuthProcessor(std::string token)
    : tokens_([&] {
        TokenTable tokens;
        tokens.Add(std::move(token), Role::kAdmin).IgnoreError();
        return tokens;
      }()) {}

grpc::Status TokenAuthProcessor::Process(
    const InputMetadata& auth_metadata, grpc::AuthContext* context,
    OutputMetadata* consumed_auth_metadata,
    OutputMetadata* /*response_metadata*/) {
  // The server auth filter passes the request's pseudo-headers too.
  const auto path = auth_metadata.find(":path");
  const absl::string_view method =
      path == auth_metadata.end()
          ? absl::string_view()
          : absl::string_view(path->second.data(), path->second.size());
  if (absl::StartsWith(method, kHealthPrefix)) return grpc::Status::OK;
  const auto header = auth_metadata.find("authorization");
  std::string value;
  if (header != auth_metadata.end()) {
    value.assign(header->second.data(), header->second.size());
  }
  absl::StatusOr<Role> role =
      tokens_.Authenticate(header == auth_metadata.end() ? nullptr : &value);
  absl::Status allowed = role.ok() ? CheckRole(*role, method) : role.status();
  if (!allowed.ok()) return api::ToGrpcStatus(allowed);
  consumed_auth_metadata->insert(std::make_pair(
      std::string(header->first.data(), header->first.size()), value));
  if (context != nullptr) {
    context->AddProperty(kRoleProperty, std::string(RoleName(*role)));
  }
  return grpc::Status::OK;
}

absl::StatusOr<std::string> ReadTokenFile(const std::string& path) {
  absl::StatusOr<std::string> text = ReadFile("token_file", path);
  if (!text.ok()) return text.status();
  const std::string token(absl::StripAsciiWhitespace(*text));
  if (token.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("token_file: ", path, " is empty"));
  }
  return token;
}

}  // namespace roboemu::server

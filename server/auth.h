// Transport security of the server: TLS credentials, the bearer-token check
// and the rule that a non-loopback listen address needs both (or an
// explicit --insecure).
#ifndef ROBOEMU_SERVER_AUTH_H_
#define ROBOEMU_SERVER_AUTH_H_

#include <grpcpp/security/auth_metadata_processor.h>
#include <grpcpp/security/server_credentials.h>

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/token_table.h"

namespace roboemu::server {

// What the server needs to know about transport security.
struct SecurityOptions {
  // PEM certificate chain and private key files; both or neither.
  std::string tls_cert_path;
  std::string tls_key_path;
  // Bearer token every call (except grpc.health.v1) must carry as
  // "authorization: Bearer <token>"; empty accepts calls without one.
  // It carries the admin role.
  std::string token;
  // More tokens, each with its role (a --token_file of "TOKEN ROLE"
  // lines); calls need one of these or `token`.
  TokenTable tokens;
  // Allows a non-loopback listen address without TLS and a token.
  bool insecure = false;
};

// Compares in time that depends only on the lengths, not on where the
// strings first differ, so a caller can't find the token byte by byte.
bool ConstantTimeEquals(absl::string_view a, absl::string_view b);

// True for 127.0.0.0/8, ::1, "localhost" and unix: addresses.
bool IsLoopbackAddress(absl::string_view listen_address);

// Checks the combination of flags for `listen_address`:
//  - tls_cert_path and tls_key_path come together;
//  - a token needs TLS (gRPC runs call-credential checks only on TLS
//    ports, and a bearer token in plaintext is readable on the wire);
//  - a non-loopback address needs TLS and a token unless `insecure`.
// FailedPrecondition or InvalidArgument naming the flags otherwise.
absl::Status CheckSecurity(absl::string_view listen_address,
                           const SecurityOptions& options);

// Returns SSL credentials from the cert/key files (checked by
// CheckSecurity), with the token processor installed when a token is set;
// insecure credentials when no TLS is configured.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const SecurityOptions& options);

// Returns options.tokens plus options.token as admin: every token the
// server accepts. Empty when calls need none.
TokenTable EffectiveTokens(const SecurityOptions& options);

// The auth property that holds the caller's role name ("viewer").
inline constexpr char kRoleProperty[] = "roboemu-role";

// Accepts a call whose "authorization" metadata is "Bearer <token>" for a
// token whose role may call the method (server/roles.h), and every call to
// grpc.health.v1.Health (probes carry no credentials). UNAUTHENTICATED
// without a valid token, PERMISSION_DENIED naming the role and the method
// when the role is too weak. Sets kRoleProperty on the call.
class TokenAuthProcessor : public grpc::AuthMetadataProcessor {
 public:
  explicit TokenAuthProcessor(TokenTable tokens) : tokens_(std::move(tokens)) {}
  // One admin token.
  explicit TokenAuthProcessor(std::string token);

  bool IsBlocking() const override { return false; }
  grpc::Status Process(const InputMetadata& auth_metadata,
                       grpc::AuthContext* context,
                       OutputMetadata* consumed_auth_metadata,
                       OutputMetadata* response_metadata) override;

 private:
  const TokenTable tokens_;
};

// Reads a token file: its content without surrounding whitespace.
// InvalidArgument if unreadable or empty.
absl::StatusOr<std::string> ReadTokenFile(const std::string& path);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_AUTH_H_

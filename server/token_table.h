// The bearer tokens a server accepts and the role each one carries
// (server/roles.h), read from a token file.
#ifndef ROBOEMU_SERVER_TOKEN_TABLE_H_
#define ROBOEMU_SERVER_TOKEN_TABLE_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/roles.h"

namespace roboemu::server {

// Immutable once built; safe for concurrent lookups.
class TokenTable {
 public:
  // Parses a token file: one "TOKEN ROLE" per line (ROLE is viewer, trainer
  // or admin), or a bare "TOKEN", which is admin (so a file holding just
  // one token keeps its old meaning). Blank lines and lines starting with
  // '#' are skipped. InvalidArgument naming `path` and the line for an
  // unknown role, extra fields or a repeated token, and for a file without
  // tokens.
  static absl::StatusOr<TokenTable> Parse(absl::string_view text,
                                          absl::string_view path);
  // Reads and parses `path`; InvalidArgument if it can't be read.
  static absl::StatusOr<TokenTable> ReadFile(const std::string& path);

  // Adds a token; InvalidArgument if it is empty, holds whitespace or is
  // already there.
  absl::Status Add(std::string token, Role role);

  bool empty() const { return entries_.empty(); }

  // Returns the role of `token`. Compares it with every entry in time that
  // depends on the lengths only, so a caller learns nothing from timing.
  std::optional<Role> Find(absl::string_view token) const;

  // Returns the role of the caller whose authorization header (gRPC
  // metadata or HTTP) is `authorization`, "Bearer <token>"; null when the
  // request has none. Unauthenticated otherwise.
  absl::StatusOr<Role> Authenticate(const std::string* authorization) const;

 private:
  std::vector<std::pair<std::string, Role>> entries_;
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_TOKEN_TABLE_H_

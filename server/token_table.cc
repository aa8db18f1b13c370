#include "server/token_table.h"

#include <algorithm>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "server/auth.h"

namespace roboemu::server {
namespace {

constexpr absl::string_view kBearer = "Bearer ";

}  // namespace

absl::StatusOr<TokenTable> TokenTable::Parse(absl::string_view text,
                                             absl::string_view path) {
  TokenTable table;
  int number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++number;
    line = absl::StripAsciiWhitespace(line);
    if (line.empty() || absl::StartsWith(line, "#")) continue;
    std::vector<absl::string_view> fields =
        absl::StrSplit(line, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    const std::string where =
        absl::StrCat("token_file: ", path, " line ", number, ": ");
    if (fields.size() > 2) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, "must be \"TOKEN\" or \"TOKEN ROLE\", got ",
                       fields.size(), " fields"));
    }
    Role role = Role::kAdmin;
    if (fields.size() == 2) {
      const std::optional<Role> parsed = ParseRole(fields[1]);
      if (!parsed.has_value()) {
        return absl::InvalidArgumentError(
            absl::StrCat(where, "unknown role \"", fields[1],
                         "\" (viewer, trainer or admin)"));
      }
      role = *parsed;
    }
    if (absl::Status status = table.Add(std::string(fields[0]), role);
        !status.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(where, status.message()));
    }
  }
  if (table.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("token_file: ", path, " holds no token"));
  }
  return table;
}

absl::StatusOr<TokenTable> TokenTable::ReadFile(const std::string& path) {
  absl::StatusOr<std::string> text = ReadTokenFile(path);
  if (!text.ok()) return text.status();
  return Parse(*text, path);
}

absl::Status TokenTable::Add(std::string token, Role role) {
  if (token.empty() || std::any_of(token.begin(), token.end(), [](char c) {
        return absl::ascii_isspace(c);
      })) {
    return absl::InvalidArgumentError(
        "token: must be non-empty without whitespace");
  }
  if (Find(token).has_value()) {
    return absl::InvalidArgumentError("token: listed twice");
  }
  entries_.emplace_back(std::move(token), role);
  return absl::OkStatus();
}

std::optional<Role> TokenTable::Find(absl::string_view token) const {
  std::optional<Role> found;
  // No early exit: every entry is compared, whichever matches.
  for (const auto& [candidate, role] : entries_) {
    if (ConstantTimeEquals(token, candidate)) found = role;
  }
  return found;
}

absl::StatusOr<Role> TokenTable::Authenticate(
    const std::string* authorization) const {
  if (authorization == nullptr) {
    return absl::UnauthenticatedError("missing bearer token");
  }
  const absl::string_view value(*authorization);
  std::optional<Role> role;
  if (absl::StartsWith(value, kBearer)) {
    role = Find(value.substr(kBearer.size()));
  }
  if (!role.has_value()) {
    return absl::UnauthenticatedError("invalid bearer token");
  }
  return *role;
}

}  // namespace roboemu::server

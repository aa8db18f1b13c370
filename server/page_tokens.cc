#include "server/page_tokens.h"

#include <cstdint>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "api/text_fields.h"
#include "core/base/status_macros.h"

namespace roboemu::server {

absl::StatusOr<int> PageSize(int requested, absl::string_view path) {
  if (requested < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": must be >= 0, got ", requested));
  }
  if (requested == 0) return 50;
  return requested > 1000 ? 1000 : requested;
}

std::string CursorToPageToken(absl::Time time, absl::string_view id) {
  return absl::StrCat(absl::ToUnixMicros(time), "/", id);
}

absl::StatusOr<ListCursor> CursorFromPageToken(absl::string_view token,
                                               absl::string_view path) {
  ListCursor cursor;
  if (token.empty()) return cursor;
  RETURN_IF_ERROR(api::CheckText(token, path, api::kMaxPageTokenBytes));
  std::pair<absl::string_view, absl::string_view> parts =
      absl::StrSplit(token, absl::MaxSplits('/', 1));
  int64_t micros = 0;
  if (!absl::SimpleAtoi(parts.first, &micros) || parts.second.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": not a page token, got \"", token, "\""));
  }
  cursor.create_time = absl::FromUnixMicros(micros);
  cursor.id = std::string(parts.second);
  return cursor;
}

}  // namespace roboemu::server

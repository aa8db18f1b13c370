// Paging of the newest-first listings (ListJobs, ListModels): page sizes
// and the opaque page tokens "<unix micros>/<id>".
#ifndef ROBOEMU_SERVER_PAGE_TOKENS_H_
#define ROBOEMU_SERVER_PAGE_TOKENS_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "server/job_store.h"

namespace roboemu::server {

// Page sizes: 0 -> 50, capped at 1000; negative is InvalidArgument naming
// `path`.
absl::StatusOr<int> PageSize(int requested, absl::string_view path);

// Returns the token of the page after the item (time, id).
std::string CursorToPageToken(absl::Time time, absl::string_view id);
// The cursor of a token (the first page for an empty one);
// InvalidArgument naming `path` for anything CursorToPageToken can't make.
absl::StatusOr<ListCursor> CursorFromPageToken(absl::string_view token,
                                               absl::string_view path);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_PAGE_TOKENS_H_

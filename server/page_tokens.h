// Paging of the newest-first listings (ListJobs, ListModels): page sizes,
// pages that fit gRPC's default receive limit, and the opaque page tokens
// "<unix micros>/<id>".
#ifndef ROBOEMU_SERVER_PAGE_TOKENS_H_
#define ROBOEMU_SERVER_PAGE_TOKENS_H_

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/repeated_field.h>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "api/time_conversions.h"
#include "server/job_store.h"

namespace roboemu::server {

// Page sizes: 0 -> 50, capped at 1000; negative is InvalidArgument naming
// `path`.
absl::StatusOr<int> PageSize(int requested, absl::string_view path);

// Most bytes of a page's items: gRPC's default receive limit (4 MiB), less
// room for the page token and the message framing.
inline constexpr size_t kMaxPageBytes = (4 << 20) - (64 << 10);

// Returns the token of the page after the item (time, id).
std::string CursorToPageToken(absl::Time time, absl::string_view id);
// The cursor of a token (the first page for an empty one);
// InvalidArgument naming `path` for anything CursorToPageToken can't make
// (api/text_fields.h's rule for page tokens first).
absl::StatusOr<ListCursor> CursorFromPageToken(absl::string_view token,
                                               absl::string_view path);

// Moves items (newest first, id and create_time fields) onto `page` while
// there are at most `limit` and their serialized size stays within
// kMaxPageBytes (the first always goes). Returns the token of the next
// page: empty if every item is on the page, so pass limit + 1 items to
// learn whether more follow.
template <typename Item>
std::string FillPage(std::vector<Item> items, int limit,
                     google::protobuf::RepeatedPtrField<Item>* page) {
  size_t bytes = 0;
  for (Item& item : items) {
    const size_t size = item.ByteSizeLong();
    // The field's tag (1 byte) and length prefix.
    const size_t framed =
        1 + google::protobuf::io::CodedOutputStream::VarintSize64(size) + size;
    if (page->size() == limit ||
        (page->size() > 0 && bytes + framed > kMaxPageBytes)) {
      const Item& last = page->Get(page->size() - 1);
      return CursorToPageToken(api::TimeFromProto(last.create_time()),
                               last.id());
    }
    bytes += framed;
    *page->Add() = std::move(item);
  }
  return "";
}

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_PAGE_TOKENS_H_

// Limits on the strings a client controls (ids, names, page tokens, display
// names): each has a length limit and one character rule, printable UTF-8
// without control characters (no \0, newline, tab, DEL or C1 controls), so
// that nothing a client stores can bloat a response, a log line or a page.
#ifndef ROBOEMU_API_TEXT_FIELDS_H_
#define ROBOEMU_API_TEXT_FIELDS_H_

#include <google/protobuf/message.h>

#include <cstddef>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace roboemu::api {

// Longest of each kind, in bytes of UTF-8.
// job_id, model_id (the server's ids are 20 bytes).
inline constexpr size_t kMaxIdBytes = 64;
// preset, standard_emulator, emulator and environment names and bases.
inline constexpr size_t kMaxNameBytes = 64;
// page_token (the server's tokens are about 40 bytes).
inline constexpr size_t kMaxPageTokenBytes = 128;
// display_name.
inline constexpr size_t kMaxDisplayNameBytes = 256;

// InvalidArgument naming `path` unless `text` has at most `max_bytes`
// bytes of valid UTF-8 without control characters (U+0000-U+001F,
// U+007F-U+009F):
//   "display_name: must be at most 256 bytes, got 4194304"
//   "display_name: must be printable UTF-8, got U+000A at byte 3"
//   "display_name: must be valid UTF-8, got byte 0xff at byte 0"
absl::Status CheckText(absl::string_view text, absl::string_view path,
                       size_t max_bytes);

// CheckText of a required id: also InvalidArgument "<path>: must not be
// empty".
absl::Status CheckId(absl::string_view id, absl::string_view path);

// CheckText of every string field of `message`, nested messages included
// (as `path`.field[index]), with the limit its name implies: job_id and
// model_id kMaxIdBytes, page_token kMaxPageTokenBytes, display_name
// kMaxDisplayNameBytes, any other kMaxNameBytes. Skips the field
// `serialized` (a model's text, checked by its parser).
absl::Status CheckTextFields(const google::protobuf::Message& message,
                             absl::string_view path);

// Returns `text` cut to at most `max_bytes` at a character boundary (for
// records stored before these limits).
absl::string_view ClampText(absl::string_view text, size_t max_bytes);

}  // namespace roboemu::api

#endif  // ROBOEMU_API_TEXT_FIELDS_H_

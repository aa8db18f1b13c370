// Structured log lines on stderr, one per event, as key=value pairs after a
// UTC timestamp:
//   ts=2026-12-12T15:41:46.123456Z event=job_finished job=job-1 state=SUCCEEDED
// Values that are not plain tokens are double-quoted with C escapes, and
// every string value is truncated, so a client-supplied name can neither
// forge a second line or key nor make a line unbounded.
#ifndef ROBOEMU_SERVER_LOG_H_
#define ROBOEMU_SERVER_LOG_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "absl/strings/string_view.h"

namespace roboemu::server {

// Longest string value logged, in bytes before quoting; longer ones are cut
// and end in "...".
inline constexpr size_t kMaxLogValueBytes = 200;

// Returns `value` as it appears after "key=": bare if it is a non-empty run
// of [A-Za-z0-9_.:/@+-], otherwise quoted with \" \\ \n \t \r and \xNN
// escapes (bytes below 0x20 or above 0x7e). Truncated to `max_bytes` first.
std::string QuoteLogValue(absl::string_view value,
                          size_t max_bytes = kMaxLogValueBytes);

// One line under construction; Emit() writes it whole with one write(2), so
// lines of concurrent threads never interleave. Not thread-safe itself.
class LogLine {
 public:
  // Starts "ts=... event=<event>".
  explicit LogLine(absl::string_view event);

  // Appends " key=value". Keys are the caller's literals, never client data.
  LogLine& Add(absl::string_view key, absl::string_view value);
  LogLine& Add(absl::string_view key, const char* value) {
    return Add(key, absl::string_view(value));
  }
  LogLine& Add(absl::string_view key, int64_t value);
  LogLine& Add(absl::string_view key, int value) {
    return Add(key, static_cast<int64_t>(value));
  }
  LogLine& Add(absl::string_view key, double value);

  // Returns the line without its newline.
  const std::string& text() const { return text_; }
  // Writes text() and a newline to stderr.
  void Emit() const;

 private:
  std::string text_;
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_LOG_H_

#include "server/log.h"

#include <unistd.h>

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace roboemu::server {
namespace {

bool IsBareChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
         (c >= '0' && c <= '9') || c == '_' || c == '.' || c == ':' ||
         c == '/' || c == '@' || c == '+' || c == '-';
}

}  // namespace

std::string QuoteLogValue(absl::string_view value, size_t max_bytes) {
  const bool truncated = value.size() > max_bytes;
  if (truncated) value = value.substr(0, max_bytes);
  bool bare = !value.empty() && !truncated;
  for (char c : value) bare = bare && IsBareChar(c);
  if (bare) return std::string(value);
  std::string out = "\"";
  for (char c : value) {
    const unsigned char u = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (u < 0x20 || u > 0x7e) {
          absl::StrAppendFormat(&out, "\\x%02x", u);
        } else {
          out += c;
        }
    }
  }
  if (truncated) out += "...";
  out += "\"";
  return out;
}

LogLine::LogLine(absl::string_view event) {
  text_ = absl::StrCat("ts=",
                       absl::FormatTime("%Y-%m-%dT%H:%M:%E6SZ", absl::Now(),
                                        absl::UTCTimeZone()),
                       " event=", QuoteLogValue(event));
}

LogLine& LogLine::Add(absl::string_view key, absl::string_view value) {
  absl::StrAppend(&text_, " ", key, "=", QuoteLogValue(value));
  return *this;
}

LogLine& LogLine::Add(absl::string_view key, int64_t value) {
  absl::StrAppend(&text_, " ", key, "=", value);
  return *this;
}

LogLine& LogLine::Add(absl::string_view key, double value) {
  // %.6g keeps lines short; NaN (an unevaluated test set) reads "nan".
  absl::StrAppend(&text_, " ", key, "=",
                  std::isfinite(value) ? absl::StrFormat("%.6g", value)
                  : std::isnan(value)
                      ? std::string("nan")
                      : std::string(value > 0 ? "inf" : "-inf"));
  return *this;
}

void LogLine::Emit() const {
  const std::string line = absl::StrCat(text_, "\n");
  // One write: stderr is unbuffered and a single write(2) of a line is not
  // interleaved with other threads' lines.
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t n =
        ::write(STDERR_FILENO, line.data() + done, line.size() - done);
    if (n <= 0) return;  // nowhere to report a failing stderr
    done += static_cast<size_t>(n);
  }
}

}  // namespace roboemu::server

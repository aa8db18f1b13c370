// JSON text that client and server write by hand around proto3 JSON: one
// string literal, escaped exactly as the proto3 JSON mapping escapes it.
#ifndef ROBOEMU_API_JSON_TEXT_H_
#define ROBOEMU_API_JSON_TEXT_H_

#include <string>

#include "absl/strings/string_view.h"

namespace roboemu::api {

// Returns `text` as a JSON string literal, quotes included.
std::string JsonString(absl::string_view text);

}  // namespace roboemu::api

#endif  // ROBOEMU_API_JSON_TEXT_H_

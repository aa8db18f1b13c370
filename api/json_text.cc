#include "api/json_text.h"

#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"

namespace roboemu::api {

std::string JsonString(absl::string_view text) {
  google::protobuf::Value value;
  value.set_string_value(std::string(text));
  std::string out;
  // A string Value always prints; the fallback keeps the result valid JSON.
  if (!google::protobuf::util::MessageToJsonString(value, &out).ok()) {
    return "\"\"";
  }
  return out;
}

}  // namespace roboemu::api

#include "client/json_output.h"

#include <iostream>

#include "google/protobuf/util/json_util.h"

namespace roboemu::client {

std::string ToJson(const google::protobuf::Message& message) {
  std::string out;
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  if (!google::protobuf::util::MessageToJsonString(message, &out, options)
           .ok()) {
    return "{}";
  }
  return out;
}

int PrintReply(bool json, const google::protobuf::Message& reply,
               const std::string& text) {
  if (json) {
    std::cout << ToJson(reply) << "\n";
  } else if (!text.empty()) {
    std::cout << text << "\n";
  }
  return 0;
}

}  // namespace roboemu::client

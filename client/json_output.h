// The --json output of the server-backed subcommands: messages in the
// proto3 JSON mapping, one object per line.
#ifndef ROBOEMU_CLIENT_JSON_OUTPUT_H_
#define ROBOEMU_CLIENT_JSON_OUTPUT_H_

#include <string>

#include "absl/strings/string_view.h"
#include "google/protobuf/message.h"

namespace roboemu::client {

// Returns `message` as JSON on one line: field names as in the proto, enums
// by name; "{}" if it cannot be printed.
std::string ToJson(const google::protobuf::Message& message);

// Prints `reply` as JSON with --json, else `text` (nothing when empty), on
// stdout; returns 0 (the exit status of a command that succeeded).
int PrintReply(bool json, const google::protobuf::Message& reply,
               const std::string& text);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_JSON_OUTPUT_H_

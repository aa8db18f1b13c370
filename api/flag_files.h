// Files named by command-line flags (certificates, keys, token files), read
// the same way by both binaries.
#ifndef ROBOEMU_API_FLAG_FILES_H_
#define ROBOEMU_API_FLAG_FILES_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace roboemu::api {

// The bytes of the file at `path`, which the flag `flag` (e.g. "--tls-ca")
// named; INVALID_ARGUMENT naming the flag and the path when it cannot be
// read.
absl::StatusOr<std::string> ReadFlagFile(absl::string_view flag,
                                         const std::string& path);

}  // namespace roboemu::api

#endif  // ROBOEMU_API_FLAG_FILES_H_

// The input and output files of the subcommands: "-" is stdin / stdout.
#ifndef ROBOEMU_CLIENT_FILE_IO_H_
#define ROBOEMU_CLIENT_FILE_IO_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace roboemu::client {

// Reads the whole of `path` ("-" = stdin). NotFound if it cannot be opened.
absl::StatusOr<std::string> ReadInput(const std::string& path);

// Writes `contents` to `path` ("-" = stdout) at once: a file is written to
// a temporary beside it and renamed, so it is never half-written.
absl::Status WriteOutput(const std::string& path, absl::string_view contents);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_FILE_IO_H_

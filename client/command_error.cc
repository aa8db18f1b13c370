#include "client/command_error.h"

#include <iostream>
#include <utility>

namespace roboemu::client {

std::string StatusCodeName(absl::StatusCode code) {
  return absl::StatusCodeToString(code);
}

int ReportError(const CommandError& error) {
  std::cerr << "roboemu: " << StatusCodeName(error.status.code()) << ": "
            << error.status.message() << "\n";
  return error.usage ? 2 : 1;
}

int ExitCode(const absl::Status& status) {
  switch (status.code()) {
    case absl::StatusCode::kOk:
      return 0;
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kNotFound:
    case absl::StatusCode::kOutOfRange:
      return 2;
    default:
      return 1;
  }
}

int FailOffline(const absl::Status& status) {
  std::cerr << "roboemu: " << status.message() << "\n";
  return ExitCode(status);
}

int FailUsage(absl::Status status) {
  return ReportError(UsageError(std::move(status)));
}

int FailServer(absl::Status status) {
  return ReportError(ServerError(std::move(status)));
}

}  // namespace roboemu::client

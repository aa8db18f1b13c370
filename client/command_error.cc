#include "client/command_error.h"

#include <iostream>
#include <utility>

#include "absl/strings/str_cat.h"
#include "api/json_text.h"

namespace roboemu::client {

std::string StatusCodeName(absl::StatusCode code) {
  return absl::StatusCodeToString(code);
}

std::string ErrorJson(const absl::Status& status) {
  return absl::StrCat(
      "{\"error\":{\"code\":", api::JsonString(StatusCodeName(status.code())),
      ",\"message\":", api::JsonString(status.message()), "}}");
}

int ReportError(const CommandError& error, bool json) {
  std::cerr << "roboemu: " << StatusCodeName(error.status.code()) << ": "
            << error.status.message() << "\n";
  if (json) std::cout << ErrorJson(error.status) << "\n" << std::flush;
  return error.usage ? 2 : 1;
}

int FailUsage(bool json, absl::Status status) {
  return ReportError(UsageError(std::move(status)), json);
}

int FailServer(bool json, absl::Status status) {
  return ReportError(ServerError(std::move(status)), json);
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

int FailOffline(bool json, const absl::Status& status) {
  std::cerr << "roboemu: " << status.message() << "\n";
  if (json) std::cout << ErrorJson(status) << "\n" << std::flush;
  return ExitCode(status);
}

}  // namespace roboemu::client

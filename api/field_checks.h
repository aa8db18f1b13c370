// Field paths in API errors: every check of a request names the offending
// field by its proto path ("custom_emulator.vehicle.width: ...",
// "inputs[3].values[1]: ...").
#ifndef ROBOEMU_API_FIELD_CHECKS_H_
#define ROBOEMU_API_FIELD_CHECKS_H_

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <functional>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace roboemu::api {

// Returns "path.field", or "field" when `path` is empty.
std::string FieldPath(absl::string_view path, absl::string_view field);

// Calls `visit` for every element of every set field of `message` that is
// not a message, nested messages included, with the element's path
// (`path`.field[index]); `index` is 0 for a field that is not repeated.
// Returns the first error `visit` returns.
absl::Status VisitFields(const google::protobuf::Message& message,
                         absl::string_view path,
                         const std::function<absl::Status(
                             const google::protobuf::Message& message,
                             const google::protobuf::FieldDescriptor& field,
                             int index, const std::string& path)>& visit);

// Returns InvalidArgument "<path>: must be finite, got <value>".
absl::Status NonFiniteError(absl::string_view path, double value);

// Returns InvalidArgument naming the first double or float field (as
// `path`.field[index]) of `message` that is NaN or infinite.
absl::Status CheckFinite(const google::protobuf::Message& message,
                         absl::string_view path);

// Returns `status` with a leading "from" in its message replaced by "to"
// (core names fields "vehicle.width"; the API names them by proto path).
absl::Status RenameField(const absl::Status& status, absl::string_view from,
                         absl::string_view to);

}  // namespace roboemu::api

#endif  // ROBOEMU_API_FIELD_CHECKS_H_

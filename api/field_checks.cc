#include "api/field_checks.h"

#include <google/protobuf/descriptor.h>

#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "core/base/status_macros.h"

namespace roboemu::api {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// The value of a double or float field (element `index` if repeated), or
// 0 for any other type.
double NumberOf(const Message& message, const FieldDescriptor* field,
                int index) {
  const Reflection* reflection = message.GetReflection();
  switch (field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return field->is_repeated()
                 ? reflection->GetRepeatedDouble(message, field, index)
                 : reflection->GetDouble(message, field);
    case FieldDescriptor::CPPTYPE_FLOAT:
      return field->is_repeated()
                 ? reflection->GetRepeatedFloat(message, field, index)
                 : reflection->GetFloat(message, field);
    default:
      return 0.0;
  }
}

}  // namespace

std::string FieldPath(absl::string_view path, absl::string_view field) {
  if (path.empty()) return std::string(field);
  return absl::StrCat(path, ".", field);
}

absl::Status NonFiniteError(absl::string_view path, double value) {
  return absl::InvalidArgumentError(
      absl::StrCat(path, ": must be finite, got ", value));
}

absl::Status VisitFields(
    const Message& message, absl::string_view path,
    const std::function<absl::Status(const Message&, const FieldDescriptor&,
                                     int, const std::string&)>& visit) {
  const Reflection* reflection = message.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  reflection->ListFields(message, &fields);
  for (const FieldDescriptor* field : fields) {
    const std::string name = FieldPath(path, field->name());
    const bool repeated = field->is_repeated();
    const int size = repeated ? reflection->FieldSize(message, field) : 1;
    for (int i = 0; i < size; ++i) {
      const std::string item =
          repeated ? absl::StrCat(name, "[", i, "]") : name;
      if (field->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
        RETURN_IF_ERROR(VisitFields(
            repeated ? reflection->GetRepeatedMessage(message, field, i)
                     : reflection->GetMessage(message, field),
            item, visit));
        continue;
      }
      RETURN_IF_ERROR(visit(message, *field, i, item));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckFinite(const Message& message, absl::string_view path) {
  return VisitFields(message, path,
                     [](const Message& m, const FieldDescriptor& field,
                        int index, const std::string& item) {
                       const double v = NumberOf(m, &field, index);
                       return std::isfinite(v) ? absl::OkStatus()
                                               : NonFiniteError(item, v);
                     });
}

absl::Status RenameField(const absl::Status& status, absl::string_view from,
                         absl::string_view to) {
  if (status.ok()) return status;
  absl::string_view message = status.message();
  if (!absl::ConsumePrefix(&message, from)) return status;
  // "from" names a whole segment: "vehicle." or "vehicle:".
  if (!message.empty() && message[0] != '.' && message[0] != ':' &&
      message[0] != '[') {
    return status;
  }
  return absl::Status(status.code(), absl::StrCat(to, message));
}

}  // namespace roboemu::api

#include "api/text_fields.h"

#include <google/protobuf/descriptor.h>

#include <cstdint>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "api/field_checks.h"
#include "core/base/status_macros.h"

namespace roboemu::api {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// Length of the UTF-8 sequence starting with `lead`, 0 if it can't start
// one.
int SequenceLength(unsigned char lead) {
  if (lead < 0x80) return 1;
  if (lead >= 0xc2 && lead <= 0xdf) return 2;
  if (lead >= 0xe0 && lead <= 0xef) return 3;
  if (lead >= 0xf0 && lead <= 0xf4) return 4;
  return 0;
}

// Decodes the sequence of `length` bytes at `s`; -1 if malformed
// (continuation bytes, overlong forms, surrogates, beyond U+10FFFF).
int32_t Decode(const unsigned char* s, int length) {
  static constexpr int32_t kMinimum[] = {0, 0, 0x80, 0x800, 0x10000};
  int32_t code = length == 1 ? s[0] : s[0] & (0x7f >> length);
  for (int i = 1; i < length; ++i) {
    if ((s[i] & 0xc0) != 0x80) return -1;
    code = (code << 6) | (s[i] & 0x3f);
  }
  if (code < kMinimum[length] || code > 0x10ffff ||
      (code >= 0xd800 && code <= 0xdfff)) {
    return -1;
  }
  return code;
}

bool IsControl(int32_t code) {
  return code < 0x20 || (code >= 0x7f && code <= 0x9f);
}

size_t LimitOf(const FieldDescriptor& field) {
  const std::string& name = field.name();
  if (name == "job_id" || name == "model_id") return kMaxIdBytes;
  if (name == "page_token") return kMaxPageTokenBytes;
  if (name == "display_name") return kMaxDisplayNameBytes;
  return kMaxNameBytes;
}

}  // namespace

absl::Status CheckText(absl::string_view text, absl::string_view path,
                       size_t max_bytes) {
  if (text.size() > max_bytes) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ": must be at most ", max_bytes, " bytes, got ", text.size()));
  }
  const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
  for (size_t i = 0; i < text.size();) {
    const int length = SequenceLength(bytes[i]);
    const int32_t code = length > 0 && i + length <= text.size()
                             ? Decode(bytes + i, length)
                             : -1;
    if (code < 0) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s: must be valid UTF-8, got byte 0x%02x at byte %d",
                          path, bytes[i], i));
    }
    if (IsControl(code)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s: must be printable UTF-8, got U+%04X at byte %d", path, code, i));
    }
    i += length;
  }
  return absl::OkStatus();
}

absl::Status CheckId(absl::string_view id, absl::string_view path) {
  if (id.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": must not be empty"));
  }
  return CheckText(id, path, kMaxIdBytes);
}

absl::Status CheckTextFields(const Message& message, absl::string_view path) {
  const Reflection* reflection = message.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  reflection->ListFields(message, &fields);
  for (const FieldDescriptor* field : fields) {
    const FieldDescriptor::CppType type = field->cpp_type();
    if (type != FieldDescriptor::CPPTYPE_STRING &&
        type != FieldDescriptor::CPPTYPE_MESSAGE) {
      continue;
    }
    if (field->name() == "serialized") continue;
    const std::string name = FieldPath(path, field->name());
    const bool repeated = field->is_repeated();
    const int size = repeated ? reflection->FieldSize(message, field) : 1;
    for (int i = 0; i < size; ++i) {
      const std::string item =
          repeated ? absl::StrCat(name, "[", i, "]") : name;
      if (type == FieldDescriptor::CPPTYPE_MESSAGE) {
        RETURN_IF_ERROR(CheckTextFields(
            repeated ? reflection->GetRepeatedMessage(message, field, i)
                     : reflection->GetMessage(message, field),
            item));
        continue;
      }
      std::string scratch;
      const std::string& text =
          repeated ? reflection->GetRepeatedStringReference(message, field, i,
                                                            &scratch)
                   : reflection->GetStringReference(message, field, &scratch);
      RETURN_IF_ERROR(CheckText(text, item, LimitOf(*field)));
    }
  }
  return absl::OkStatus();
}

absl::string_view ClampText(absl::string_view text, size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  size_t end = max_bytes;
  // Back off continuation bytes, so no character is cut in two.
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xc0) == 0x80) {
    --end;
  }
  return text.substr(0, end);
}

}  // namespace roboemu::api

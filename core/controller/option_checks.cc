#include "core/controller/option_checks.h"

#include <cmath>

#include "absl/strings/str_format.h"

namespace roboemu {

absl::Status CheckFields(absl::string_view prefix,
                         absl::Span<const NamedValue> fields, bool positive) {
  for (const auto& [field, value] : fields) {
    const bool ok = positive ? value > 0.0 : value >= 0.0;
    if (!(std::isfinite(value) && ok)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s.%s: must be %s 0, got %g", prefix, field,
                          positive ? ">" : ">=", value));
    }
  }
  return absl::OkStatus();
}

}  // namespace roboemu

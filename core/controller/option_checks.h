// Range checks of option fields shared by the controller layer's Validate
// functions.
#ifndef ROBOEMU_CORE_CONTROLLER_OPTION_CHECKS_H_
#define ROBOEMU_CORE_CONTROLLER_OPTION_CHECKS_H_

#include <utility>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace roboemu {

using NamedValue = std::pair<const char*, double>;

// Returns OK when every value is finite and >= 0 (> 0 when `positive`),
// else InvalidArgument for the first one that is not, e.g.
// "bptt.cost.temperature: must be > 0, got 0" for prefix "bptt".
absl::Status CheckFields(absl::string_view prefix,
                         absl::Span<const NamedValue> fields, bool positive);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_OPTION_CHECKS_H_

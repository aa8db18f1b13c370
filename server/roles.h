// Who may call what: the roles a bearer token carries and the one table
// from method to the least role allowed, applied by the gRPC port's token
// processor and by the HTTP port alike.
#ifndef ROBOEMU_SERVER_ROLES_H_
#define ROBOEMU_SERVER_ROLES_H_

#include <optional>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace roboemu::server {

// Ordered: each role may do everything the ones before it may.
enum class Role {
  // List, get, watch, query, status, metrics.
  kViewer = 0,
  // Also start, stop, resume, import.
  kTrainer = 1,
  // Also delete.
  kAdmin = 2,
};

// The HTTP port's scrape of /metrics, a "method" of the table like the RPCs.
inline constexpr absl::string_view kMetricsMethod = "GET /metrics";

// Returns "viewer", "trainer" or "admin".
absl::string_view RoleName(Role role);
// Returns the role named `name` (as RoleName spells it); nullopt otherwise.
std::optional<Role> ParseRole(absl::string_view name);

// Returns the least role allowed to call `method`, a full gRPC method name
// ("roboemu.v1.Trainer/StartJob", a leading '/' allowed) or kMetricsMethod.
// A method the table does not know needs kAdmin.
Role MinimumRole(absl::string_view method);

// OK if `role` may call `method`; otherwise PermissionDenied naming both:
// "role viewer may not call roboemu.v1.Trainer/StartJob (needs trainer)".
absl::Status CheckRole(Role role, absl::string_view method);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_ROLES_H_

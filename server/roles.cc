#include "server/roles.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace roboemu::server {
namespace {

struct Entry {
  absl::string_view method;  // "Service/Method", or "Service/*" for all
  Role role;
};

constexpr Entry kTable[] = {
    {"roboemu.v1.Trainer/ListJobs", Role::kViewer},
    {"roboemu.v1.Trainer/GetJob", Role::kViewer},
    {"roboemu.v1.Trainer/WatchJob", Role::kViewer},
    {"roboemu.v1.Trainer/ServerStatus", Role::kViewer},
    {"roboemu.v1.Trainer/StartJob", Role::kTrainer},
    {"roboemu.v1.Trainer/StopJob", Role::kTrainer},
    {"roboemu.v1.Trainer/ResumeJob", Role::kTrainer},
    {"roboemu.v1.Trainer/DeleteJob", Role::kAdmin},
    {"roboemu.v1.Emulators/ListModels", Role::kViewer},
    {"roboemu.v1.Emulators/GetModel", Role::kViewer},
    {"roboemu.v1.Emulators/Query", Role::kViewer},
    {"roboemu.v1.Emulators/QueryStream", Role::kViewer},
    {"roboemu.v1.Emulators/ExportModel", Role::kViewer},
    {"roboemu.v1.Emulators/ImportModel", Role::kTrainer},
    {"roboemu.v1.Emulators/DeleteModel", Role::kAdmin},
    // Analytic simulation only computes: a query.
    {"roboemu.v1.Simulator/*", Role::kViewer},
    // Reading the schema is reading.
    {"grpc.reflection.v1alpha.ServerReflection/*", Role::kViewer},
    {kMetricsMethod, Role::kViewer},
};

}  // namespace

absl::string_view RoleName(Role role) {
  switch (role) {
    case Role::kViewer:
      return "viewer";
    case Role::kTrainer:
      return "trainer";
    case Role::kAdmin:
      return "admin";
  }
  return "?";
}

std::optional<Role> ParseRole(absl::string_view name) {
  for (Role role : {Role::kViewer, Role::kTrainer, Role::kAdmin}) {
    if (name == RoleName(role)) return role;
  }
  return std::nullopt;
}

Role MinimumRole(absl::string_view method) {
  absl::ConsumePrefix(&method, "/");
  for (const Entry& entry : kTable) {
    absl::string_view service = entry.method;
    if (absl::ConsumeSuffix(&service, "/*")
            ? absl::StartsWith(method, absl::StrCat(service, "/"))
            : method == entry.method) {
      return entry.role;
    }
  }
  return Role::kAdmin;
}

absl::Status CheckRole(Role role, absl::string_view method) {
  const Role needed = MinimumRole(method);
  if (role >= needed) return absl::OkStatus();
  absl::ConsumePrefix(&method, "/");
  return absl::PermissionDeniedError(
      absl::StrCat("role ", RoleName(role), " may not call ", method,
                   " (needs ", RoleName(needed), ")"));
}

}  // namespace roboemu::server

// Opens the JobStore a --db value names.
#ifndef ROBOEMU_SERVER_JOB_STORE_FACTORY_H_
#define ROBOEMU_SERVER_JOB_STORE_FACTORY_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/job_store.h"

namespace roboemu::server {

// Opens a PostgresJobStore for a PostgreSQL URL (IsPostgresUrl), otherwise an
// SqliteJobStore on the file `db` (":memory:": a private in-memory
// database). Errors as those stores' Open().
absl::StatusOr<std::unique_ptr<JobStore>> OpenJobStore(absl::string_view db);

// Returns `db` fit for logs: a URL without its password.
std::string StoreDisplayName(absl::string_view db);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_JOB_STORE_FACTORY_H_

#include "server/job_store_factory.h"

#include <utility>

#include "core/base/status_macros.h"
#include "server/postgres_connection.h"
#include "server/postgres_job_store.h"
#include "server/sqlite_job_store.h"

namespace roboemu::server {

absl::StatusOr<std::unique_ptr<JobStore>> OpenJobStore(absl::string_view db) {
  if (IsPostgresUrl(db)) {
    PostgresJobStore::Options options;
    options.url = std::string(db);
    ASSIGN_OR_RETURN(std::unique_ptr<PostgresJobStore> store,
                     PostgresJobStore::Open(options));
    return std::unique_ptr<JobStore>(std::move(store));
  }
  SqliteJobStore::Options options;
  options.path = std::string(db);
  ASSIGN_OR_RETURN(std::unique_ptr<SqliteJobStore> store,
                   SqliteJobStore::Open(options));
  return std::unique_ptr<JobStore>(std::move(store));
}

std::string StoreDisplayName(absl::string_view db) {
  return IsPostgresUrl(db) ? RedactPostgresUrl(db) : std::string(db);
}

}  // namespace roboemu::server

#include "server/job_store.h"

#include "absl/strings/str_cat.h"

namespace roboemu::server {

std::string NewerSchemaMessage(int stored_version, int supported_version) {
  return absl::StrCat("store schema version ", stored_version,
                      " is newer than this server's ", supported_version,
                      ": upgrade roboemu-server");
}

}  // namespace roboemu::server

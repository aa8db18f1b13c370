#include "tests/testing/server_process.h"

#include "absl/strings/str_cat.h"

namespace roboemu::testing {

absl::StatusOr<std::unique_ptr<ServerProcess>> ServerProcess::Start(
    const std::string& binary, const std::string& db_path,
    const std::string& scratch_dir, const std::vector<std::string>& extra_flags,
    absl::Duration timeout) {
  client::ServerProcess::Options options;
  options.binary = binary;
  options.flags = {absl::StrCat("--db=", db_path)};
  options.flags.insert(options.flags.end(), extra_flags.begin(),
                       extra_flags.end());
  options.scratch_dir = scratch_dir;
  options.timeout = timeout;
  std::unique_ptr<ServerProcess> process(new ServerProcess());
  absl::Status status = process->Launch(options);
  if (!status.ok()) return status;
  return process;
}

}  // namespace roboemu::testing

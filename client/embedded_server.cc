#include "client/embedded_server.h"

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "absl/strings/str_cat.h"

namespace roboemu::client {
namespace {

// roboemu-server beside this executable, or in ../server/.
absl::StatusOr<std::string> FindServerBinary() {
  std::error_code error;
  const std::filesystem::path self =
      std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) {
    return absl::FailedPreconditionError(
        "--server-binary: cannot locate this executable; pass the path of "
        "roboemu-server");
  }
  for (const std::filesystem::path& candidate :
       {self.parent_path() / "roboemu-server",
        self.parent_path().parent_path() / "server" / "roboemu-server"}) {
    if (std::filesystem::exists(candidate)) return candidate.string();
  }
  return absl::FailedPreconditionError(
      absl::StrCat("--server-binary: no roboemu-server beside ", self.string(),
                   "; pass its path or --server ADDR"));
}

}  // namespace

absl::StatusOr<std::unique_ptr<EmbeddedServer>> EmbeddedServer::Start(
    const std::string& binary, int threads) {
  ServerProcess::Options options;
  options.binary = binary;
  if (options.binary.empty()) {
    absl::StatusOr<std::string> found = FindServerBinary();
    if (!found.ok()) return found.status();
    options.binary = *std::move(found);
  }
  const char* tmp = std::getenv("TMPDIR");
  std::string dir = absl::StrCat(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp",
                                 "/roboemu-embedded.XXXXXX");
  if (mkdtemp(dir.data()) == nullptr) {
    return absl::InternalError(absl::StrCat("mkdtemp: ", std::strerror(errno)));
  }
  std::unique_ptr<EmbeddedServer> server(new EmbeddedServer());
  server->dir_ = dir;
  options.flags = {absl::StrCat("--db=", dir, "/store.db"),
                   absl::StrCat("--threads=", threads)};
  options.scratch_dir = dir;
  options.die_with_parent = true;
  // The server's log would interleave with the progress lines.
  options.stderr_path = absl::StrCat(dir, "/server.log");
  absl::StatusOr<std::unique_ptr<ServerProcess>> process =
      ServerProcess::Start(options);
  if (!process.ok()) return process.status();
  server->process_ = *std::move(process);
  return server;
}

EmbeddedServer::~EmbeddedServer() {
  if (process_ != nullptr && process_->pid() > 0) {
    // Terminate kills it if it does not exit in time.
    process_->Terminate(absl::Seconds(30)).IgnoreError();
  }
  process_.reset();
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

}  // namespace roboemu::client

// roboemu-server: the gRPC training server. Flags (server/server_flags.h)
// and signals only; everything else is server::Server.
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "absl/time/clock.h"
#include "core/base/process_tuning.h"
#include "server/job_store_factory.h"
#include "server/server.h"
#include "server/server_flags.h"

int main(int argc, char** argv) {
  roboemu::TuneProcess();
  roboemu::server::ServerFlags flags;
  CLI::App app{"roboemu-server: trains and serves neural-network emulators"};
  roboemu::server::AddServerFlags(&app, &flags);
  if (std::optional<int> exit_code = roboemu::server::ParseServerFlags(
          &app, std::vector<std::string>(argv, argv + argc), std::cerr)) {
    return *exit_code;
  }
  roboemu::server::Server::Options& options = flags.options;
  const std::string& port_file = flags.port_file;
  const std::string& token_file = flags.token_file;

  // Usage errors (exit 2): an unreadable token file, or security flags that
  // don't fit --listen.
  if (!token_file.empty()) {
    absl::StatusOr<roboemu::server::TokenTable> tokens =
        roboemu::server::TokenTable::ReadFile(token_file);
    if (!tokens.ok()) {
      std::fprintf(stderr, "roboemu-server: %s\n",
                   std::string(tokens.status().message()).c_str());
      return 2;
    }
    options.security.tokens = *std::move(tokens);
  } else if (const char* env = std::getenv("ROBOEMU_TOKEN");
             env != nullptr && *env != '\0') {
    options.security.token = env;
  }
  for (const std::string& address :
       {options.listen_address, options.http_listen_address}) {
    if (absl::Status status =
            roboemu::server::CheckSecurity(address, options.security);
        !status.ok()) {
      std::fprintf(stderr, "roboemu-server: %s\n",
                   std::string(status.message()).c_str());
      return 2;
    }
  }

  // Block the signals before any thread starts, so every thread inherits
  // the mask and only sigwait below sees them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  absl::StatusOr<std::unique_ptr<roboemu::server::Server>> server =
      roboemu::server::Server::Start(options);
  if (!server.ok()) {
    std::fprintf(stderr, "roboemu-server: %s\n",
                 server.status().ToString().c_str());
    return 1;
  }
  std::fprintf(stderr, "roboemu-server: listening on port %d, store %s\n",
               (*server)->port(),
               roboemu::server::StoreDisplayName(options.store_path).c_str());
  if (!port_file.empty()) {
    // Write then rename, so a reader never sees a partial file.
    const std::string tmp = port_file + ".tmp";
    {
      std::ofstream out(tmp);
      out << (*server)->port() << "\n";
      if (!out) {
        std::fprintf(stderr, "roboemu-server: cannot write %s\n", tmp.c_str());
        return 1;
      }
    }
    if (std::rename(tmp.c_str(), port_file.c_str()) != 0) {
      std::fprintf(stderr, "roboemu-server: cannot write %s\n",
                   port_file.c_str());
      return 1;
    }
  }

  int signal_number = 0;
  sigwait(&signals, &signal_number);
  std::fprintf(stderr, "roboemu-server: signal %d, shutting down\n",
               signal_number);
  (*server)->Shutdown(absl::Now() + absl::Seconds(flags.shutdown_seconds));
  server->reset();
  std::fprintf(stderr, "roboemu-server: stopped\n");
  return 0;
}

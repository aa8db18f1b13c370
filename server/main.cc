// roboemu-server: the gRPC training server. Flags only; everything else is
// server::Server.
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "absl/time/clock.h"
#include "server/job_store_factory.h"
#include "server/server.h"

int main(int argc, char** argv) {
  roboemu::server::Server::Options options;
  options.pool_threads = static_cast<int>(std::thread::hardware_concurrency());
  if (options.pool_threads < 1) options.pool_threads = 1;
  std::string port_file;
  double shutdown_seconds = 10.0;
  std::string token_file;

  CLI::App app{"roboemu-server: trains and serves neural-network emulators"};
  app.add_option("--listen", options.listen_address, "host:port to listen on")
      ->capture_default_str();
  app.add_option("--db", options.store_path,
                 "SQLite database file, or postgresql:// URL")
      ->capture_default_str();
  app.add_option("--threads", options.pool_threads, "compute pool threads")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max_running_jobs", options.max_running_jobs,
                 "jobs training at once")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max_queued_jobs", options.max_queued_jobs,
                 "jobs waiting to run")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--port_file", port_file,
                 "write the bound port here once serving (for --listen=...:0)");
  app.add_option("--shutdown_seconds", shutdown_seconds,
                 "grace period for open calls at shutdown")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--tls_cert", options.security.tls_cert_path,
                 "PEM certificate chain; serves TLS (with --tls_key)");
  app.add_option("--tls_key", options.security.tls_key_path,
                 "PEM private key of --tls_cert");
  app.add_option("--token_file", token_file,
                 "file holding the bearer token every call must carry "
                 "(default: env ROBOEMU_TOKEN); needs TLS");
  app.add_option("--max_receive_message_bytes",
                 options.max_receive_message_bytes,
                 "largest request accepted (RESOURCE_EXHAUSTED beyond)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max_hidden_units", options.max_hidden_units,
                 "largest hidden layer a job may ask for")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max_patterns_per_set", options.max_patterns_per_set,
                 "most training (and test) patterns a job may ask for")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max_stored_jobs", options.max_stored_jobs,
                 "most jobs the store keeps (StartJob: RESOURCE_EXHAUSTED at "
                 "this many; delete finished jobs to make room)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max_curve_points_per_job",
                 options.max_curve_points_per_job,
                 "most curve points kept per job (StartJob: INVALID_ARGUMENT "
                 "when max_cycles / report_every exceeds it)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max_query_rows", options.max_query_rows,
                 "most input rows per Query call")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("--insecure", options.security.insecure,
               "allow a non-loopback --listen without TLS and a token");
  CLI11_PARSE(app, argc, argv);

  // Usage errors (exit 2): an unreadable token file, or security flags that
  // don't fit --listen.
  if (!token_file.empty()) {
    absl::StatusOr<std::string> token =
        roboemu::server::ReadTokenFile(token_file);
    if (!token.ok()) {
      std::fprintf(stderr, "roboemu-server: %s\n",
                   std::string(token.status().message()).c_str());
      return 2;
    }
    options.security.token = *std::move(token);
  } else if (const char* env = std::getenv("ROBOEMU_TOKEN");
             env != nullptr && *env != '\0') {
    options.security.token = env;
  }
  if (absl::Status status = roboemu::server::CheckSecurity(
          options.listen_address, options.security);
      !status.ok()) {
    std::fprintf(stderr, "roboemu-server: %s\n",
                 std::string(status.message()).c_str());
    return 2;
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
  (*server)->Shutdown(absl::Now() + absl::Seconds(shutdown_seconds));
  server->reset();
  std::fprintf(stderr, "roboemu-server: stopped\n");
  return 0;
}

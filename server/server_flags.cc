#include "server/server_flags.h"

#include <algorithm>
#include <thread>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"

namespace roboemu::server {

Server::Options ServerFlags::DefaultServerOptions() {
  Server::Options options;
  options.pool_threads =
      std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return options;
}

void AddServerFlags(CLI::App* app, ServerFlags* flags) {
  Server::Options& options = flags->options;
  JobManager::Options& manager = options.manager;
  app->add_option("--listen", options.listen_address, "host:port to listen on")
      ->capture_default_str();
  app->add_option("--db", options.store_path,
                  "SQLite database file, or postgresql:// URL")
      ->capture_default_str();
  app->add_option("--threads", options.pool_threads, "compute pool threads")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--training-nice", options.training_background,
                  "run training at background priority (SCHED_BATCH, nice "
                  "+10, yielding every 200 us) so queries are served first; "
                  "false to disable")
      ->capture_default_str();
  app->add_option("--max-running-jobs", manager.max_running_jobs,
                  "jobs training at once")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--max-queued-jobs", manager.max_queued_jobs,
                  "jobs waiting to run")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app->add_option(
      "--port-file", flags->port_file,
      "write the bound port here once serving (for --listen=...:0)");
  app->add_option("--shutdown-seconds", flags->shutdown_seconds,
                  "grace period at shutdown: running jobs may reach a "
                  "checkpoint and open calls finish")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app->add_option("--tls-cert", options.security.tls_cert_path,
                  "PEM certificate chain; serves TLS (with --tls-key)");
  app->add_option("--tls-key", options.security.tls_key_path,
                  "PEM private key of --tls-cert");
  app->add_option("--token-file", flags->token_file,
                  "file of the bearer tokens calls must carry: one token "
                  "(admin) or \"TOKEN ROLE\" lines, ROLE viewer, trainer "
                  "or admin (default: env ROBOEMU_TOKEN, admin); needs TLS");
  app->add_option("--max-receive-message-bytes",
                  options.max_receive_message_bytes,
                  "largest request accepted (RESOURCE_EXHAUSTED beyond)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--max-hidden-units", manager.max_hidden_units,
                  "largest hidden layer a job may ask for")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--max-patterns-per-set", manager.max_patterns_per_set,
                  "most training (and test) patterns a job may ask for")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--max-stored-jobs", manager.max_stored_jobs,
                  "most jobs the store keeps (StartJob: RESOURCE_EXHAUSTED "
                  "at this many; delete finished jobs to make room)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--max-curve-points-per-job",
                  manager.max_curve_points_per_job,
                  "most curve points kept per job (StartJob: "
                  "INVALID_ARGUMENT when max_cycles / report_every exceeds "
                  "it)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--max-query-rows", options.max_query_rows,
                  "most input rows per Query or QueryStream call (a unary "
                  "answer is also held under 4 MB)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--http-listen", options.http_listen_address,
                  "host:port of the web dashboard, its JSON API and /metrics "
                  "(off by default; the TLS and token rules of --listen)");
  app->add_flag("--insecure", options.security.insecure,
                "allow a non-loopback --listen without TLS and a token");
  AddQueueFlags(app, &manager);
}

void AddQueueFlags(CLI::App* app, JobManager::Options* manager) {
  app->add_option("--replica-id", manager->replica_id,
                  "this replica's name in a shared store (default: "
                  "replica-<random hex>)");
  // Durations as seconds, fractions allowed.
  auto seconds = [app](const char* name, absl::Duration* target,
                       const char* help) {
    app->add_option_function<double>(
           name, [target](double value) { *target = absl::Seconds(value); },
           help)
        ->default_str(absl::StrCat(absl::ToDoubleSeconds(*target)))
        ->check(CLI::PositiveNumber);
  };
  seconds("--lease-seconds", &manager->lease,
          "a claimed job's lease: a replica silent this long loses its jobs "
          "to the others");
  seconds("--heartbeat-seconds", &manager->heartbeat,
          "how often a replica renews its leases and requeues expired ones "
          "(less than --lease-seconds)");
  seconds("--queue-poll-seconds", &manager->queue_poll,
          "how often idle runners look for jobs other replicas queued");
}

std::vector<std::string> RenameDeprecatedFlags(
    const CLI::App& app, const std::vector<std::string>& args,
    std::ostream& log) {
  std::vector<std::string> renamed;
  renamed.reserve(args.size());
  bool flags_ended = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (i == 0 || flags_ended || !absl::StartsWith(arg, "--")) {
      renamed.push_back(arg);
      continue;
    }
    if (arg == "--") flags_ended = true;
    const size_t equals = arg.find('=');
    const std::string name = arg.substr(2, equals - 2);
    const std::string dashed = absl::StrReplaceAll(name, {{"_", "-"}});
    if (dashed == name || app.get_option_no_throw("--" + dashed) == nullptr) {
      renamed.push_back(arg);
      continue;
    }
    log << "roboemu-server: --" << name << " is deprecated, use --" << dashed
        << "\n";
    renamed.push_back(absl::StrCat(
        "--", dashed, equals == std::string::npos ? "" : arg.substr(equals)));
  }
  return renamed;
}

std::optional<int> ParseServerFlags(CLI::App* app,
                                    const std::vector<std::string>& args,
                                    std::ostream& log) {
  std::vector<std::string> renamed = RenameDeprecatedFlags(*app, args, log);
  std::vector<char*> argv;
  for (std::string& arg : renamed) argv.push_back(arg.data());
  try {
    app->parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& error) {
    return app->exit(error);
  }
  return std::nullopt;
}

}  // namespace roboemu::server

// The roboemu gRPC server: store, compute pool, job manager, model registry
// and the three services, plus health checking and reflection.
#ifndef ROBOEMU_SERVER_SERVER_H_
#define ROBOEMU_SERVER_SERVER_H_

#include <grpcpp/channel.h>
#include <grpcpp/server.h>
#include <grpcpp/support/channel_arguments.h>

#include <memory>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "core/base/thread_pool.h"
#include "server/active_calls.h"
#include "server/auth.h"
#include "server/emulators_service.h"
#include "server/health_service.h"
#include "server/http_api.h"
#include "server/http_server.h"
#include "server/job_manager.h"
#include "server/job_store.h"
#include "server/model_registry.h"
#include "server/server_metrics.h"
#include "server/server_status.h"
#include "server/simulator_service.h"
#include "server/trainer_service.h"

namespace roboemu::server {

// Owns everything it runs. Start() returns a serving server; Shutdown() may
// be called from any thread, once or more; Wait() blocks until it is done.
class Server {
 public:
  struct Options {
    // host:port to listen on; port 0 picks a free one (see port()). Empty
    // listens nowhere (InProcessChannel only).
    std::string listen_address = "127.0.0.1:50051";
    // SQLite database path (":memory:" for a throwaway store) or a
    // postgresql:// URL (OpenJobStore).
    std::string store_path = "roboemu.db";
    // Threads of the shared compute pool.
    int pool_threads = 2;
    // Training yields to the RPC threads: the pool's workers and the job
    // runners (which work on their job's chunks too) run at background
    // priority (SetCurrentThreadBackground, core/base/thread_pool.h).
    bool training_background = true;
    // Jobs training at once and waiting, per-job limits (StartJob fails
    // with InvalidArgument naming the limit beyond them), stored jobs and
    // curve points.
    JobManager::Options manager;
    // Training function; DefaultTrainFunction() when empty.
    TrainFunction train;
    // WatchJob's poll interval.
    absl::Duration watch_poll = absl::Milliseconds(200);
    // TLS, bearer token, --insecure; checked by CheckSecurity() against
    // listen_address (a non-loopback address needs TLS and a token).
    SecurityOptions security;
    // Largest request message accepted, bytes; larger ones fail with
    // RESOURCE_EXHAUSTED before any handler runs. gRPC's own default.
    int max_receive_message_bytes = 4 << 20;
    // Rows per Emulators.Query call (InvalidArgument beyond).
    int max_query_rows = EmulatorsServiceImpl::kMaxQueryRows;
    // host:port of the dashboard's HTTP port (server/http_server.h), under
    // the same CheckSecurity() rules and TLS files; empty serves none.
    std::string http_listen_address;
  };

  // Opens the store (recovering unfinished jobs; FailedPrecondition when it
  // is not writable), starts the runners and the gRPC server. Unavailable
  // if the address can't be bound;
  // FailedPrecondition / InvalidArgument from CheckSecurity().
  static absl::StatusOr<std::unique_ptr<Server>> Start(const Options& options);

  // Shuts down if still running.
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Returns the bound port (0 without a listen address).
  int port() const { return port_; }
  // Returns the bound HTTP port (0 without an HTTP listen address).
  int http_port() const {
    return http_server_ == nullptr ? 0 : http_server_->port();
  }

  // In order: the health status of the server and of each service becomes
  // NOT_SERVING (health watchers receive it and their streams end); the
  // job manager shuts down (JobManager::Shutdown: queued jobs stay queued,
  // running ones are checkpointed if that fits and end INTERRUPTED); the
  // HTTP port stops; calls still open may finish until `deadline`; then the
  // gRPC server stops, cancelling what is left and closing idle client
  // connections at once, and every thread is joined.
  void Shutdown(absl::Time deadline = absl::Now() + absl::Seconds(5))
      ABSL_LOCKS_EXCLUDED(mu_);
  // Blocks until Shutdown() has completed.
  void Wait() ABSL_LOCKS_EXCLUDED(mu_);

  // Returns a channel to this server that bypasses the network.
  std::shared_ptr<grpc::Channel> InProcessChannel(
      const grpc::ChannelArguments& args = grpc::ChannelArguments());

 private:
  Server() = default;

  // Constant after Start; destroyed in reverse order of construction.
  std::unique_ptr<ServerMetrics> metrics_;
  std::unique_ptr<JobStore> store_;
  std::unique_ptr<ThreadPool> pool_;
  std::unique_ptr<JobManager> manager_;
  std::unique_ptr<ModelRegistry> registry_;
  std::unique_ptr<ServerStatusReporter> status_;
  std::unique_ptr<TrainerServiceImpl> trainer_service_;
  std::unique_ptr<EmulatorsServiceImpl> emulators_service_;
  std::unique_ptr<SimulatorServiceImpl> simulator_service_;
  std::unique_ptr<HealthServiceImpl> health_service_;
  ActiveCalls active_calls_;
  // The scrapes' own window of pool utilisation.
  std::unique_ptr<ServerStatusReporter> metrics_status_;
  std::unique_ptr<HttpApi> http_api_;
  std::unique_ptr<HttpServer> http_server_;
  std::unique_ptr<grpc::Server> grpc_server_;
  int port_ = 0;

  absl::Mutex mu_;
  absl::CondVar done_cv_;  // shutdown_done_ was set
  bool shutdown_started_ ABSL_GUARDED_BY(mu_) = false;
  bool shutdown_done_ ABSL_GUARDED_BY(mu_) = false;
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_SERVER_H_

#include "server/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/base/status_macros.h"
#include "core/base/thread_pool.h"
#include "server/job_store_factory.h"
#include "server/log.h"
#include "server/postgres_connection.h"
#include "server/rpc_log_interceptor.h"

namespace roboemu::server {

absl::StatusOr<std::unique_ptr<Server>> Server::Start(const Options& options) {
  if (options.pool_threads < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("threads: must be >= 1, got ", options.pool_threads));
  }
  if (options.max_receive_message_bytes < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_receive_message_bytes: must be >= 1, got ",
                     options.max_receive_message_bytes));
  }
  RETURN_IF_ERROR(CheckSecurity(options.listen_address, options.security));
  RETURN_IF_ERROR(CheckSecurity(options.http_listen_address, options.security));
  ASSIGN_OR_RETURN(std::shared_ptr<grpc::ServerCredentials> credentials,
                   MakeServerCredentials(options.security));
  std::unique_ptr<Server> server(new Server());
  server->metrics_ = std::make_unique<ServerMetrics>();
  ASSIGN_OR_RETURN(server->store_, OpenJobStore(options.store_path));
  server->pool_ = std::make_unique<ThreadPool>(options.pool_threads,
                                               options.training_background
                                                   ? ThreadPriority::kBackground
                                                   : ThreadPriority::kNormal);
  JobManager::Options manager_options = options.manager;
  manager_options.curve_points_written =
      server->metrics_->curve_points_written();
  // Other replicas may share a PostgreSQL store, never an SQLite file.
  manager_options.shared_store = IsPostgresUrl(options.store_path);
  server->registry_ = std::make_unique<ModelRegistry>(ModelRegistry::Options(),
                                                      server->store_.get());
  ModelRegistry* registry = server->registry_.get();
  const EmulatorLookup models = [registry](absl::string_view id) {
    return registry->Get(id);
  };
  TrainFunction train =
      options.train ? options.train : DefaultTrainFunction(models);
  if (options.training_background) {
    // A runner thread only ever runs jobs, so it may stay in the
    // background once moved there (best effort, as the pool's workers).
    train = [train](const ResolvedJob& job, ThreadPool* pool,
                    const TrainingHooks& hooks) {
      SetCurrentThreadBackground().IgnoreError();
      return train(job, pool, hooks);
    };
  }
  ASSIGN_OR_RETURN(server->manager_,
                   JobManager::Create(manager_options, server->store_.get(),
                                      server->pool_.get(), std::move(train)));
  TrainerServiceImpl::Options trainer_options;
  trainer_options.watch_poll = options.watch_poll;
  server->status_ = std::make_unique<ServerStatusReporter>(
      ROBOEMU_VERSION, server->pool_.get(), server->manager_.get(),
      server->store_.get());
  server->trainer_service_ = std::make_unique<TrainerServiceImpl>(
      trainer_options, server->manager_.get(), server->status_.get(), models);
  server->emulators_service_ = std::make_unique<EmulatorsServiceImpl>(
      server->registry_.get(), options.max_query_rows,
      QueryMetrics{server->metrics_->query_duration(),
                   server->metrics_->query_rows()});
  server->simulator_service_ = std::make_unique<SimulatorServiceImpl>(registry);

  server->health_service_ =
      std::make_unique<HealthServiceImpl>(std::vector<std::string>{
          v1::Trainer::service_full_name(), v1::Emulators::service_full_name(),
          v1::Simulator::service_full_name()});

  // Ours, which ends its watches at shutdown, instead of gRPC's default.
  grpc::EnableDefaultHealthCheckService(false);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  if (!options.listen_address.empty()) {
    builder.AddListeningPort(options.listen_address, credentials,
                             &server->port_);
  }
  builder.SetMaxReceiveMessageSize(options.max_receive_message_bytes);
  std::vector<
      std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>>
      interceptors;
  interceptors.push_back(std::make_unique<RpcLogInterceptorFactory>());
  interceptors.push_back(
      std::make_unique<ActiveCallsInterceptorFactory>(&server->active_calls_));
  builder.experimental().SetInterceptorCreators(std::move(interceptors));
  builder.RegisterService(server->trainer_service_.get());
  builder.RegisterService(server->emulators_service_.get());
  builder.RegisterService(server->simulator_service_.get());
  builder.RegisterService(server->health_service_.get());
  server->grpc_server_ = builder.BuildAndStart();
  if (server->grpc_server_ == nullptr ||
      (!options.listen_address.empty() && server->port_ == 0)) {
    server->manager_->Shutdown(absl::Now());
    return absl::UnavailableError(
        absl::StrCat("listen: cannot bind ", options.listen_address));
  }
  if (!options.http_listen_address.empty()) {
    server->http_api_ = std::make_unique<HttpApi>(
        server->trainer_service_.get(), server->emulators_service_.get(),
        server->simulator_service_.get(), server->manager_.get(),
        server->registry_.get());
    HttpServer::Options http_options;
    http_options.listen_address = options.http_listen_address;
    http_options.security = options.security;
    http_options.watch_poll = options.watch_poll;
    server->metrics_status_ = std::make_unique<ServerStatusReporter>(
        ROBOEMU_VERSION, server->pool_.get(), server->manager_.get(),
        server->store_.get());
    Server* self = server.get();
    absl::StatusOr<std::unique_ptr<HttpServer>> http = HttpServer::Start(
        http_options, server->http_api_.get(), server->manager_.get(), [self] {
          return self->metrics_->Scrape(self->manager_.get(),
                                        self->metrics_status_.get());
        });
    if (!http.ok()) {
      server->Shutdown();
      return http.status();
    }
    server->http_server_ = *std::move(http);
  }
  return server;
}

Server::~Server() {
  Shutdown();
  Wait();
}

void Server::Shutdown(absl::Time deadline) {
  {
    absl::MutexLock lock(&mu_);
    if (shutdown_started_) return;
    shutdown_started_ = true;
  }
  if (health_service_ != nullptr) health_service_->Shutdown();
  // Jobs next, so open WatchJob streams see final states and end.
  if (manager_ != nullptr) manager_->Shutdown(deadline);
  if (http_server_ != nullptr) http_server_->Stop();
  if (grpc_server_ != nullptr) {
    // gRPC's shutdown would also wait for idle connections to close, up to
    // the deadline: wait for the open calls only, then stop at once.
    if (!active_calls_.WaitUntilIdle(deadline)) {
      LogLine("shutdown").Add("cancelled_calls", active_calls_.count()).Emit();
    }
    grpc_server_->Shutdown(absl::ToChronoTime(absl::Now()));
    grpc_server_->Wait();
  }
  absl::MutexLock lock(&mu_);
  shutdown_done_ = true;
  done_cv_.SignalAll();
}

void Server::Wait() {
  absl::MutexLock lock(&mu_);
  while (!shutdown_done_) done_cv_.Wait(&mu_);
}

std::shared_ptr<grpc::Channel> Server::InProcessChannel(
    const grpc::ChannelArguments& args) {
  return grpc_server_->InProcessChannel(args);
}

}  // namespace roboemu::server

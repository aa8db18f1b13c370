#include "server/server_status.h"

#include <algorithm>
#include <utility>

#include "absl/time/clock.h"
#include "api/time_conversions.h"
#include "core/base/status_macros.h"

namespace roboemu::server {

ServerStatusReporter::ServerStatusReporter(std::string version,
                                           ThreadPool* pool,
                                           JobManager* manager, JobStore* store)
    : version_(std::move(version)),
      pool_(pool),
      manager_(manager),
      store_(store),
      start_time_(absl::Now()),
      last_time_(start_time_),
      last_busy_seconds_(pool->BusySeconds()) {}

absl::Status ServerStatusReporter::Fill(v1::ServerStatusResponse* response) {
  ASSIGN_OR_RETURN(const StoreStats stats, store_->Stats());
  const JobManager::Activity activity = manager_->CurrentActivity();
  const absl::Time now = absl::Now();
  const double busy = pool_->BusySeconds();
  double window = 0.0, busy_delta = 0.0;
  {
    absl::MutexLock lock(&mu_);
    window = absl::ToDoubleSeconds(now - last_time_);
    busy_delta = busy - last_busy_seconds_;
    last_time_ = now;
    last_busy_seconds_ = busy;
  }
  const int threads = pool_->num_threads();
  // BusySeconds counts ParallelFor callers' chunks too, so it can pass
  // threads x window; the fraction is of the pool's capacity.
  const double utilization =
      window > 0 ? std::clamp(busy_delta / (threads * window), 0.0, 1.0) : 0.0;

  response->set_version(version_);
  api::TimeToProto(start_time_, response->mutable_start_time());
  response->set_uptime_seconds(absl::ToDoubleSeconds(now - start_time_));
  response->set_pool_threads(threads);
  response->set_pool_utilization(utilization);
  response->set_utilization_window_seconds(window);
  response->set_running_jobs(activity.running_jobs);
  response->set_queued_jobs(activity.queued_jobs);
  response->set_max_running_jobs(manager_->options().max_running_jobs);
  response->set_max_queued_jobs(manager_->options().max_queued_jobs);
  response->set_cycles_per_second(activity.cycles_per_second);
  response->set_stored_jobs(stats.jobs);
  response->set_stored_models(stats.models);
  response->set_store_bytes(stats.bytes);
  response->set_max_stored_jobs(manager_->options().max_stored_jobs);
  response->set_replica_id(manager_->replica_id());
  response->set_cluster_queued_jobs(stats.queued_jobs);
  response->set_cluster_running_jobs(stats.running_jobs);
  return FillAliveReplicas(now, response);
}

absl::Status ServerStatusReporter::FillAliveReplicas(
    absl::Time now, v1::ServerStatusResponse* response) {
  absl::StatusOr<std::vector<ReplicaRecord>> replicas = store_->ListReplicas();
  if (absl::IsUnimplemented(replicas.status())) {
    // A store of one process: this replica is the cluster.
    response->add_alive_replicas(manager_->replica_id());
    return absl::OkStatus();
  }
  RETURN_IF_ERROR(replicas.status());
  const absl::Time oldest = now - manager_->options().lease;
  for (const ReplicaRecord& replica : *replicas) {
    if (replica.heartbeat_time >= oldest) {
      response->add_alive_replicas(replica.id);
    }
  }
  return absl::OkStatus();
}

}  // namespace roboemu::server

// The figures of the ServerStatus RPC: version, uptime, pool utilisation,
// running and queued jobs, training speed and store size, and the cluster
// of replicas that share the store.
#ifndef ROBOEMU_SERVER_SERVER_STATUS_H_
#define ROBOEMU_SERVER_SERVER_STATUS_H_

#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "core/base/thread_pool.h"
#include "roboemu/v1/trainer.pb.h"
#include "server/job_manager.h"
#include "server/job_store.h"

namespace roboemu::server {

// Utilisation is measured between consecutive Fill() calls (the first
// since construction), from ThreadPool::BusySeconds(). Thread-safe.
class ServerStatusReporter {
 public:
  // None owned; all must outlive the reporter.
  ServerStatusReporter(std::string version, ThreadPool* pool,
                       JobManager* manager, JobStore* store);

  // Fills every field of `response`; the store's error if it can't be
  // measured.
  absl::Status Fill(v1::ServerStatusResponse* response)
      ABSL_LOCKS_EXCLUDED(mu_);

 private:
  // The replicas whose heartbeat is younger than the lease at `now`.
  absl::Status FillAliveReplicas(absl::Time now,
                                 v1::ServerStatusResponse* response);

  const std::string version_;
  ThreadPool* const pool_;     // Not owned.
  JobManager* const manager_;  // Not owned.
  JobStore* const store_;      // Not owned.
  const absl::Time start_time_;

  absl::Mutex mu_;
  // The previous sample: when, and the pool's busy seconds then.
  absl::Time last_time_ ABSL_GUARDED_BY(mu_);
  double last_busy_seconds_ ABSL_GUARDED_BY(mu_) = 0.0;
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_SERVER_STATUS_H_

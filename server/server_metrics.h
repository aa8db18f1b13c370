// The server's Prometheus metrics (GET /metrics on the HTTP port): what the
// RPC paths count as they go, and gauges read from the job manager and the
// store at each scrape.
#ifndef ROBOEMU_SERVER_SERVER_METRICS_H_
#define ROBOEMU_SERVER_SERVER_METRICS_H_

#include <string>

#include "server/job_manager.h"
#include "server/metrics.h"
#include "server/server_status.h"

namespace roboemu::server {

// Thread-safe. Owned by Server, which hands the counters to the code that
// increments them (each at one place) before it builds that code.
class ServerMetrics {
 public:
  // Upper bounds of roboemu_query_duration_seconds, seconds.
  static std::vector<double> QueryDurationBuckets();

  ServerMetrics();

  // roboemu_curve_points_written_total: points the job runners stored.
  Counter* curve_points_written() const { return curve_points_written_; }
  // roboemu_query_rows_total and roboemu_query_duration_seconds: rows and
  // durations of the Emulators.Query calls answered.
  Counter* query_rows() const { return query_rows_; }
  Histogram* query_duration() const { return query_duration_; }

  // Reads the gauges, then returns every metric in the text format:
  // roboemu_jobs{state}, one per state, from the store (the manager lists
  // every stored job: at most max_stored_jobs rows); per running job
  // roboemu_job_cycles_per_second{job_id}; roboemu_queue_depth,
  // roboemu_pool_busy_ratio (busy thread-seconds over capacity since the
  // previous Fill() of `status`, so give the scrapes a reporter of their
  // own) and roboemu_store_bytes. Neither is owned. A gauge whose source
  // fails keeps its previous value.
  std::string Scrape(JobManager* manager, ServerStatusReporter* status);

 private:
  // Constant after construction; each owned by registry_.
  MetricsRegistry registry_;
  Counter* curve_points_written_;
  Counter* query_rows_;
  Histogram* query_duration_;
  LabeledGauge* jobs_;
  LabeledGauge* job_cycles_per_second_;
  Gauge* queue_depth_;
  Gauge* pool_busy_ratio_;
  Gauge* store_bytes_;
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_SERVER_METRICS_H_

#include "server/server_metrics.h"

#include <map>
#include <vector>

#include "api/names.h"
#include "roboemu/v1/trainer.pb.h"

namespace roboemu::server {
namespace {

// Counts the stored jobs by state, a page at a time.
absl::StatusOr<std::map<v1::JobState, int64_t>> CountJobs(JobManager* manager) {
  constexpr int kPage = 1000;
  std::map<v1::JobState, int64_t> counts;
  ListCursor cursor;
  while (true) {
    absl::StatusOr<std::vector<JobRecord>> page =
        manager->List(std::nullopt, cursor, kPage);
    if (!page.ok()) return page.status();
    for (const JobRecord& job : *page) ++counts[job.state];
    if (static_cast<int>(page->size()) < kPage) return counts;
    cursor.create_time = page->back().create_time;
    cursor.id = page->back().id;
  }
}

}  // namespace

std::vector<double> ServerMetrics::QueryDurationBuckets() {
  return {0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01,
          0.025,  0.05,    0.1,    0.25,  0.5,    1,     2.5};
}

ServerMetrics::ServerMetrics()
    : curve_points_written_(registry_.AddCounter(
          "roboemu_curve_points_written_total",
          "Curve points the job runners persisted to the store.")),
      query_rows_(
          registry_.AddCounter("roboemu_query_rows_total",
                               "Input rows answered by Emulators.Query.")),
      query_duration_(registry_.AddHistogram(
          "roboemu_query_duration_seconds",
          "Wall time of the Emulators.Query calls answered.",
          QueryDurationBuckets())),
      jobs_(registry_.AddLabeledGauge("roboemu_jobs", "Stored jobs by state.",
                                      "state")),
      job_cycles_per_second_(registry_.AddLabeledGauge(
          "roboemu_job_cycles_per_second",
          "Training cycles per second of each running job, over its run.",
          "job_id")),
      queue_depth_(registry_.AddGauge("roboemu_queue_depth",
                                      "Jobs waiting for a runner.")),
      pool_busy_ratio_(registry_.AddGauge(
          "roboemu_pool_busy_ratio",
          "Busy fraction of the compute pool since the previous scrape.")),
      store_bytes_(registry_.AddGauge(
          "roboemu_store_bytes",
          "Bytes the store occupies (database file and write-ahead log).")) {}

std::string ServerMetrics::Scrape(JobManager* manager,
                                  ServerStatusReporter* status) {
  if (absl::StatusOr<std::map<v1::JobState, int64_t>> counts =
          CountJobs(manager);
      counts.ok()) {
    LabeledGauge::Samples samples;
    for (int value = v1::JobState_MIN; value <= v1::JobState_MAX; ++value) {
      const auto state = static_cast<v1::JobState>(value);
      if (state == v1::JOB_STATE_UNSPECIFIED || !v1::JobState_IsValid(value)) {
        continue;
      }
      const auto it = counts->find(state);
      samples.emplace_back(api::JobStateName(state),
                           it == counts->end() ? 0.0 : it->second);
    }
    jobs_->Set(std::move(samples));
  }
  const JobManager::Activity activity = manager->CurrentActivity();
  job_cycles_per_second_->Set(
      LabeledGauge::Samples(activity.job_cycles_per_second.begin(),
                            activity.job_cycles_per_second.end()));
  queue_depth_->Set(activity.queued_jobs);
  v1::ServerStatusResponse response;
  if (status->Fill(&response).ok()) {
    pool_busy_ratio_->Set(response.pool_utilization());
    store_bytes_->Set(static_cast<double>(response.store_bytes()));
  }
  return registry_.Render();
}

}  // namespace roboemu::server

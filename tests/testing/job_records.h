// Job and curve records with known contents, and the cycles of a stored
// curve, for the JobStore and JobManager tests.
#ifndef ROBOEMU_TESTS_TESTING_JOB_RECORDS_H_
#define ROBOEMU_TESTS_TESTING_JOB_RECORDS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/time/time.h"
#include "gtest/gtest.h"
#include "server/job_store.h"

namespace roboemu::testing {

// A job created at `create_us` whose request is a few non-text bytes.
inline server::JobRecord MakeJob(const std::string& id, int64_t create_us,
                                 v1::JobState state = v1::JOB_STATE_QUEUED) {
  server::JobRecord job;
  job.id = id;
  job.display_name = "name of " + id;
  job.request = std::string(
      "\x0a\x03"
      "en1",
      5);
  job.state = state;
  job.create_time = absl::FromUnixMicros(create_us);
  return job;
}

// A curve point whose every field is a simple function of `cycle`.
inline CycleReport Point(int64_t cycle) {
  CycleReport p;
  p.cycle = cycle;
  p.train_rms_pct = 10.0 / (cycle + 1);
  p.test_rms_pct = 11.0 / (cycle + 1);
  p.learning_rate_hidden = 0.5;
  p.learning_rate_output = 0.25;
  p.elapsed_seconds = 0.125 * cycle;
  p.noise_applied = cycle % 2 == 0;
  p.step_reversed = cycle % 3 == 0;
  return p;
}

// The cycles of job `id`'s stored curve, in order (a failed read fails the
// test and gives none).
inline std::vector<int64_t> StoredCycles(server::JobStore* store,
                                         const std::string& id) {
  std::vector<int64_t> cycles;
  auto curve = store->ReadCurve(id, 0, 100000);
  EXPECT_TRUE(curve.ok()) << curve.status();
  if (curve.ok()) {
    for (const CycleReport& p : *curve) cycles.push_back(p.cycle);
  }
  return cycles;
}

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_JOB_RECORDS_H_

#include "server/curve_writer.h"

#include <cstdint>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/in_memory_job_store.h"
#include "tests/testing/job_records.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::roboemu::testing::StoredCycles;
using ::testing::ElementsAre;
using ::testing::IsEmpty;

CycleReport Point(int64_t cycle) {
  CycleReport point;
  point.cycle = cycle;
  point.train_rms_pct = 100.0 / cycle;
  point.test_rms_pct = 200.0 / cycle;
  point.elapsed_seconds = 0.5 * cycle;
  return point;
}

class CurveWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    record_.id = "job-1";
    record_.state = v1::JOB_STATE_RUNNING;
    ASSERT_THAT(store_.CreateJob(record_), IsOk());
  }

  InMemoryJobStore store_;
  JobRecord record_;
  int flushes_ = 0;
};

TEST_F(CurveWriterTest, WritesFullBatchesAndTheRestOnFlush) {
  CurveWriter::Options options;
  options.flush_points = 2;
  options.flush_interval = absl::Hours(1);
  CurveWriter writer(options, &store_, &record_, 0, [this] { ++flushes_; });
  ASSERT_THAT(writer.Add(Point(1)), IsOk());
  EXPECT_THAT(StoredCycles(&store_, "job-1"), IsEmpty());
  ASSERT_THAT(writer.Add(Point(2)), IsOk());
  EXPECT_THAT(StoredCycles(&store_, "job-1"), ElementsAre(1, 2));
  ASSERT_THAT(writer.Add(Point(3)), IsOk());
  EXPECT_EQ(flushes_, 1);
  ASSERT_THAT(writer.Flush(), IsOk());
  EXPECT_THAT(StoredCycles(&store_, "job-1"), ElementsAre(1, 2, 3));
  EXPECT_EQ(flushes_, 2);
  // Nothing pending: no write, no callback.
  ASSERT_THAT(writer.Flush(), IsOk());
  EXPECT_EQ(flushes_, 2);
  // The stored record carries the last point's figures.
  auto stored = store_.GetJob("job-1");
  ASSERT_THAT(stored, IsOk());
  EXPECT_EQ(stored->cycles, 3);
  EXPECT_DOUBLE_EQ(stored->train_rms_pct, 100.0 / 3);
  EXPECT_DOUBLE_EQ(stored->test_rms_pct, 200.0 / 3);
  EXPECT_DOUBLE_EQ(stored->elapsed_seconds, 1.5);
}

TEST_F(CurveWriterTest, FlushesEveryPointOnceTheIntervalHasPassed) {
  CurveWriter::Options options;
  options.flush_points = 100;
  options.flush_interval = absl::ZeroDuration();
  CurveWriter writer(options, &store_, &record_, 0, [this] { ++flushes_; });
  ASSERT_THAT(writer.Add(Point(1)), IsOk());
  ASSERT_THAT(writer.Add(Point(2)), IsOk());
  EXPECT_THAT(StoredCycles(&store_, "job-1"), ElementsAre(1, 2));
  EXPECT_EQ(flushes_, 2);
}

TEST_F(CurveWriterTest, KeepsAtMostMaxPointsCountingEarlierRuns) {
  CurveWriter::Options options;
  options.flush_points = 2;
  options.max_points = 5;
  // A resumed run: 2 points are stored already.
  CurveWriter writer(options, &store_, &record_, 2, nullptr);
  for (int64_t cycle = 3; cycle <= 8; ++cycle) {
    ASSERT_THAT(writer.Add(Point(cycle)), IsOk());
  }
  ASSERT_THAT(writer.Flush(), IsOk());
  EXPECT_THAT(StoredCycles(&store_, "job-1"), ElementsAre(3, 4, 5));
  // The figures still follow the run past the cap.
  EXPECT_EQ(store_.GetJob("job-1")->cycles, 8);
  EXPECT_EQ(record_.cycles, 8);
}

TEST_F(CurveWriterTest, ReturnsTheStoresError) {
  JobRecord unknown;
  unknown.id = "job-unknown";
  CurveWriter::Options options;
  options.flush_points = 1;
  CurveWriter writer(options, &store_, &unknown, 0, nullptr);
  EXPECT_THAT(writer.Add(Point(1)), StatusIs(absl::StatusCode::kNotFound));
}

}  // namespace
}  // namespace roboemu::server

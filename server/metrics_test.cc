// The registry's text exposition format, line for line.
#include "server/metrics.h"

#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu::server {
namespace {

TEST(MetricsRegistryTest, RendersEveryKindInOrder) {
  MetricsRegistry registry;
  Counter* rows = registry.AddCounter("demo_rows_total", "Rows answered.");
  Gauge* depth = registry.AddGauge("demo_queue_depth", "Jobs waiting.");
  LabeledGauge* jobs =
      registry.AddLabeledGauge("demo_jobs", "Jobs by state.", "state");
  Histogram* latency = registry.AddHistogram("demo_latency_seconds",
                                             "Call latency.", {0.01, 0.1, 1});
  rows->Increment(3);
  rows->Increment();
  depth->Set(2.5);
  jobs->Set({{"RUNNING", 1}, {"QUEUED", 0}});
  // 0.01 lands in its own bound's bucket (le is inclusive), 5 only in +Inf.
  for (double seconds : {0.004, 0.01, 0.05, 0.5, 5.0}) {
    latency->Observe(seconds);
  }
  EXPECT_EQ(registry.Render(),
            "# HELP demo_rows_total Rows answered.\n"
            "# TYPE demo_rows_total counter\n"
            "demo_rows_total 4\n"
            "# HELP demo_queue_depth Jobs waiting.\n"
            "# TYPE demo_queue_depth gauge\n"
            "demo_queue_depth 2.5\n"
            "# HELP demo_jobs Jobs by state.\n"
            "# TYPE demo_jobs gauge\n"
            "demo_jobs{state=\"RUNNING\"} 1\n"
            "demo_jobs{state=\"QUEUED\"} 0\n"
            "# HELP demo_latency_seconds Call latency.\n"
            "# TYPE demo_latency_seconds histogram\n"
            "demo_latency_seconds_bucket{le=\"0.01\"} 2\n"
            "demo_latency_seconds_bucket{le=\"0.1\"} 3\n"
            "demo_latency_seconds_bucket{le=\"1\"} 4\n"
            "demo_latency_seconds_bucket{le=\"+Inf\"} 5\n"
            "demo_latency_seconds_sum 5.564\n"
            "demo_latency_seconds_count 5\n");
}

TEST(MetricsRegistryTest, ReplacingLabeledSamplesDropsOldOnes) {
  MetricsRegistry registry;
  LabeledGauge* rate =
      registry.AddLabeledGauge("demo_cycles_per_second", "Per job.", "job_id");
  rate->Set({{"job-a", 10}, {"job-b", 20}});
  rate->Set({{"job-b", 30}});
  EXPECT_EQ(registry.Render(),
            "# HELP demo_cycles_per_second Per job.\n"
            "# TYPE demo_cycles_per_second gauge\n"
            "demo_cycles_per_second{job_id=\"job-b\"} 30\n");
}

TEST(MetricsRegistryTest, EscapesHelpAndLabelValues) {
  MetricsRegistry registry;
  LabeledGauge* gauge = registry.AddLabeledGauge(
      "demo_names", "Back\\slash and\nnewline.", "name");
  gauge->Set({{"a\"b\\c\nd", 1}});
  EXPECT_EQ(registry.Render(),
            "# HELP demo_names Back\\\\slash and\\nnewline.\n"
            "# TYPE demo_names gauge\n"
            "demo_names{name=\"a\\\"b\\\\c\\nd\"} 1\n");
}

TEST(MetricsRegistryTest, FormatsValues) {
  EXPECT_EQ(MetricsRegistry::FormatValue(0), "0");
  EXPECT_EQ(MetricsRegistry::FormatValue(-3), "-3");
  EXPECT_EQ(MetricsRegistry::FormatValue(123456789012), "123456789012");
  EXPECT_EQ(MetricsRegistry::FormatValue(0.1), "0.1");
  EXPECT_EQ(MetricsRegistry::FormatValue(0.00025), "0.00025");
  // The fewest digits that read back exactly: 16 and 17 of them.
  EXPECT_EQ(MetricsRegistry::FormatValue(1.0 / 3), "0.3333333333333333");
  EXPECT_EQ(MetricsRegistry::FormatValue(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(MetricsRegistry::FormatValue(1e300), "1e+300");
  EXPECT_EQ(MetricsRegistry::FormatValue(std::nan("")), "NaN");
  EXPECT_EQ(
      MetricsRegistry::FormatValue(std::numeric_limits<double>::infinity()),
      "+Inf");
  EXPECT_EQ(
      MetricsRegistry::FormatValue(-std::numeric_limits<double>::infinity()),
      "-Inf");
}

TEST(MetricsRegistryTest, ConcurrentUpdatesAreAllCounted) {
  MetricsRegistry registry;
  Counter* counter = registry.AddCounter("demo_events_total", "Events.");
  Histogram* histogram = registry.AddHistogram("demo_sizes", "Sizes.", {1, 10});
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 1000; ++i) {
        counter->Increment(2);
        histogram->Observe(i % 20);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(counter->value(), 8000u);
  const Histogram::Snapshot snapshot = histogram->snapshot();
  // Per thread, i % 20 in {0, 1}: 100 values, {0..10}: 550, all: 1000.
  EXPECT_EQ(snapshot.cumulative, (std::vector<uint64_t>{400, 2200, 4000}));
  EXPECT_EQ(snapshot.count, 4000u);
  // Per thread 50 rounds of 0 + 1 + ... + 19 = 190.
  EXPECT_EQ(snapshot.sum, 4 * 50 * 190.0);
}

}  // namespace
}  // namespace roboemu::server

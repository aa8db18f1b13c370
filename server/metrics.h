// A small metrics registry rendered in the Prometheus text exposition
// format (version 0.0.4): counters, gauges, one-label gauges and
// histograms. No global state: whoever owns the registry passes its
// metrics to the code that updates them.
#ifndef ROBOEMU_SERVER_METRICS_H_
#define ROBOEMU_SERVER_METRICS_H_

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"

namespace roboemu::server {

// A monotonic count. Thread-safe and lock-free.
class Counter {
 public:
  void Increment(uint64_t amount = 1) {
    value_.fetch_add(amount, std::memory_order_relaxed);
  }
  uint64_t value() const { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<uint64_t> value_{0};
};

// A value that goes up and down. Thread-safe and lock-free.
class Gauge {
 public:
  void Set(double value) { value_.store(value, std::memory_order_relaxed); }
  double value() const { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<double> value_{0.0};
};

// A gauge with one label whose samples are replaced together, for values
// read at scrape time (one per job state, one per running job).
// Thread-safe.
class LabeledGauge {
 public:
  using Samples = std::vector<std::pair<std::string, double>>;

  // Replaces every sample: (label value, value) pairs, rendered in order.
  void Set(Samples samples) ABSL_LOCKS_EXCLUDED(mu_);
  Samples samples() const ABSL_LOCKS_EXCLUDED(mu_);

 private:
  mutable absl::Mutex mu_;
  Samples samples_ ABSL_GUARDED_BY(mu_);
};

// Counts observations into buckets by upper bound (each counted in the
// first bucket whose bound is >= the value, and in +Inf). Thread-safe.
class Histogram {
 public:
  // `upper_bounds`: finite and strictly increasing (asserted).
  explicit Histogram(std::vector<double> upper_bounds);

  void Observe(double value) ABSL_LOCKS_EXCLUDED(mu_);

  struct Snapshot {
    // Cumulative counts, one per upper bound, then +Inf (== count).
    std::vector<uint64_t> cumulative;
    double sum = 0.0;
    uint64_t count = 0;
  };
  Snapshot snapshot() const ABSL_LOCKS_EXCLUDED(mu_);
  const std::vector<double>& upper_bounds() const { return upper_bounds_; }

 private:
  const std::vector<double> upper_bounds_;
  mutable absl::Mutex mu_;
  // Per bucket (not cumulative), the last one +Inf.
  std::vector<uint64_t> counts_ ABSL_GUARDED_BY(mu_);
  double sum_ ABSL_GUARDED_BY(mu_) = 0.0;
};

// Owns the metrics and renders them, in the order they were added.
// Thread-safe. Names follow Prometheus conventions: [a-zA-Z_:][a-zA-Z0-9_:]*,
// counters end in "_total", units are base units ("_seconds", "_bytes");
// a bad or repeated name is a programmer error (asserted).
class MetricsRegistry {
 public:
  // Each returns a metric the registry owns, valid for its lifetime.
  Counter* AddCounter(absl::string_view name, absl::string_view help)
      ABSL_LOCKS_EXCLUDED(mu_);
  Gauge* AddGauge(absl::string_view name, absl::string_view help)
      ABSL_LOCKS_EXCLUDED(mu_);
  LabeledGauge* AddLabeledGauge(absl::string_view name, absl::string_view help,
                                absl::string_view label)
      ABSL_LOCKS_EXCLUDED(mu_);
  Histogram* AddHistogram(absl::string_view name, absl::string_view help,
                          std::vector<double> upper_bounds)
      ABSL_LOCKS_EXCLUDED(mu_);

  // Returns every metric: "# HELP", "# TYPE" and its samples, one per line.
  std::string Render() const ABSL_LOCKS_EXCLUDED(mu_);

  // Returns `value` as the format writes it: integers without a fraction,
  // others in the fewest digits that read back exactly, NaN, +Inf, -Inf.
  static std::string FormatValue(double value);

 private:
  struct Family {
    std::string name;
    std::string help;
    std::string label;  // LabeledGauge only
    std::unique_ptr<Counter> counter;
    std::unique_ptr<Gauge> gauge;
    std::unique_ptr<LabeledGauge> labeled;
    std::unique_ptr<Histogram> histogram;
  };
  Family* AddFamily(absl::string_view name, absl::string_view help)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  mutable absl::Mutex mu_;
  std::vector<std::unique_ptr<Family>> families_ ABSL_GUARDED_BY(mu_);
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_METRICS_H_

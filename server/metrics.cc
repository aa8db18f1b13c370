#include "server/metrics.h"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"

namespace roboemu::server {
namespace {

[[maybe_unused]] bool IsMetricName(absl::string_view name) {
  if (name.empty() || absl::ascii_isdigit(name[0])) return false;
  for (const char c : name) {
    if (!absl::ascii_isalnum(c) && c != '_' && c != ':') return false;
  }
  return true;
}

std::string EscapeHelp(absl::string_view text) {
  return absl::StrReplaceAll(text, {{"\\", "\\\\"}, {"\n", "\\n"}});
}

std::string EscapeLabelValue(absl::string_view text) {
  return absl::StrReplaceAll(text,
                             {{"\\", "\\\\"}, {"\"", "\\\""}, {"\n", "\\n"}});
}

}  // namespace

void LabeledGauge::Set(Samples samples) {
  absl::MutexLock lock(&mu_);
  samples_ = std::move(samples);
}

LabeledGauge::Samples LabeledGauge::samples() const {
  absl::MutexLock lock(&mu_);
  return samples_;
}

Histogram::Histogram(std::vector<double> upper_bounds)
    : upper_bounds_(std::move(upper_bounds)),
      counts_(upper_bounds_.size() + 1, 0) {
  for (size_t i = 0; i < upper_bounds_.size(); ++i) {
    assert(std::isfinite(upper_bounds_[i]));
    assert(i == 0 || upper_bounds_[i - 1] < upper_bounds_[i]);
  }
}

void Histogram::Observe(double value) {
  size_t bucket = 0;
  while (bucket < upper_bounds_.size() && value > upper_bounds_[bucket]) {
    ++bucket;
  }
  absl::MutexLock lock(&mu_);
  ++counts_[bucket];
  sum_ += value;
}

Histogram::Snapshot Histogram::snapshot() const {
  Snapshot snapshot;
  absl::MutexLock lock(&mu_);
  uint64_t running = 0;
  for (const uint64_t count : counts_) {
    running += count;
    snapshot.cumulative.push_back(running);
  }
  snapshot.count = running;
  snapshot.sum = sum_;
  return snapshot;
}

MetricsRegistry::Family* MetricsRegistry::AddFamily(absl::string_view name,
                                                    absl::string_view help) {
  assert(IsMetricName(name));
  for ([[maybe_unused]] const auto& family : families_) {
    assert(family->name != name);
  }
  families_.push_back(std::make_unique<Family>());
  Family* family = families_.back().get();
  family->name = std::string(name);
  family->help = std::string(help);
  return family;
}

Counter* MetricsRegistry::AddCounter(absl::string_view name,
                                     absl::string_view help) {
  assert(absl::EndsWith(name, "_total"));
  absl::MutexLock lock(&mu_);
  Family* family = AddFamily(name, help);
  family->counter = std::make_unique<Counter>();
  return family->counter.get();
}

Gauge* MetricsRegistry::AddGauge(absl::string_view name,
                                 absl::string_view help) {
  absl::MutexLock lock(&mu_);
  Family* family = AddFamily(name, help);
  family->gauge = std::make_unique<Gauge>();
  return family->gauge.get();
}

LabeledGauge* MetricsRegistry::AddLabeledGauge(absl::string_view name,
                                               absl::string_view help,
                                               absl::string_view label) {
  assert(IsMetricName(label) && label != "le");
  absl::MutexLock lock(&mu_);
  Family* family = AddFamily(name, help);
  family->label = std::string(label);
  family->labeled = std::make_unique<LabeledGauge>();
  return family->labeled.get();
}

Histogram* MetricsRegistry::AddHistogram(absl::string_view name,
                                         absl::string_view help,
                                         std::vector<double> upper_bounds) {
  absl::MutexLock lock(&mu_);
  Family* family = AddFamily(name, help);
  family->histogram = std::make_unique<Histogram>(std::move(upper_bounds));
  return family->histogram.get();
}

std::string MetricsRegistry::FormatValue(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+Inf" : "-Inf";
  if (value == std::trunc(value) && std::fabs(value) < 1e15) {
    return absl::StrCat(static_cast<int64_t>(value));
  }
  char text[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(text, sizeof(text), "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

std::string MetricsRegistry::Render() const {
  std::string out;
  absl::MutexLock lock(&mu_);
  for (const auto& family : families_) {
    const std::string& name = family->name;
    const char* type = family->counter     ? "counter"
                       : family->histogram ? "histogram"
                                           : "gauge";
    absl::StrAppend(&out, "# HELP ", name, " ", EscapeHelp(family->help),
                    "\n# TYPE ", name, " ", type, "\n");
    if (family->counter != nullptr) {
      absl::StrAppend(&out, name, " ", family->counter->value(), "\n");
    } else if (family->gauge != nullptr) {
      absl::StrAppend(&out, name, " ", FormatValue(family->gauge->value()),
                      "\n");
    } else if (family->labeled != nullptr) {
      for (const auto& [label, value] : family->labeled->samples()) {
        absl::StrAppend(&out, name, "{", family->label, "=\"",
                        EscapeLabelValue(label), "\"} ", FormatValue(value),
                        "\n");
      }
    } else {
      const Histogram& histogram = *family->histogram;
      const Histogram::Snapshot snapshot = histogram.snapshot();
      for (size_t i = 0; i < snapshot.cumulative.size(); ++i) {
        const std::string bound = i < histogram.upper_bounds().size()
                                      ? FormatValue(histogram.upper_bounds()[i])
                                      : "+Inf";
        absl::StrAppend(&out, name, "_bucket{le=\"", bound, "\"} ",
                        snapshot.cumulative[i], "\n");
      }
      absl::StrAppend(&out, name, "_sum ", FormatValue(snapshot.sum), "\n",
                      name, "_count ", snapshot.count, "\n");
    }
  }
  return out;
}

}  // namespace roboemu::server

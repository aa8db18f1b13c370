#include "server/curve_writer.h"

#include <algorithm>
#include <utility>

#include "absl/time/clock.h"
#include "server/log.h"

namespace roboemu::server {

CurveWriter::CurveWriter(const Options& options, JobStore* store,
                         JobRecord* record, int64_t kept_points,
                         std::function<void()> on_flush)
    : options_(options),
      store_(store),
      record_(record),
      on_flush_(std::move(on_flush)),
      last_flush_(absl::Now()),
      kept_points_(kept_points) {}

absl::Status CurveWriter::Add(const CycleReport& point) {
  pending_.push_back(point);
  if (static_cast<int>(pending_.size()) >= options_.flush_points ||
      absl::Now() - last_flush_ >= options_.flush_interval) {
    return Flush();
  }
  return absl::OkStatus();
}

absl::Status CurveWriter::Flush() {
  if (pending_.empty()) return absl::OkStatus();
  const CycleReport last = pending_.back();
  const int64_t room = std::max<int64_t>(options_.max_points - kept_points_, 0);
  if (static_cast<int64_t>(pending_.size()) > room) {
    pending_.resize(room);
    if (!capped_) {
      capped_ = true;
      LogLine("curve_capped")
          .Add("job", record_->id)
          .Add("points", options_.max_points)
          .Emit();
    }
  }
  kept_points_ += static_cast<int64_t>(pending_.size());
  record_->cycles = last.cycle;
  record_->train_rms_pct = last.train_rms_pct;
  record_->test_rms_pct = last.test_rms_pct;
  record_->elapsed_seconds = last.elapsed_seconds;
  const absl::Status status =
      store_->RecordProgress(*record_, pending_, record_->attempt);
  if (status.ok() && options_.points_written != nullptr) {
    options_.points_written->Increment(pending_.size());
  }
  pending_.clear();
  last_flush_ = absl::Now();
  if (on_flush_) on_flush_();
  return status;
}

}  // namespace roboemu::server

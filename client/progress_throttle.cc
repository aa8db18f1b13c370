#include "client/progress_throttle.h"

#include <utility>

namespace roboemu::client {

ProgressThrottle::ProgressThrottle(absl::Duration interval, Clock clock)
    : interval_(interval), clock_(std::move(clock)) {}

std::optional<std::string> ProgressThrottle::Offer(std::string line) {
  const absl::Time now = clock_();
  if (now - last_ < interval_) {
    pending_ = std::move(line);
    return std::nullopt;
  }
  last_ = now;
  pending_.reset();
  return line;
}

std::optional<std::string> ProgressThrottle::Finish() {
  std::optional<std::string> line = std::move(pending_);
  pending_.reset();
  return line;
}

}  // namespace roboemu::client

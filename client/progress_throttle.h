// Thins a stream of progress lines for a log or a pipe: a job reports
// every cycle, far more often than anyone reads.
#ifndef ROBOEMU_CLIENT_PROGRESS_THROTTLE_H_
#define ROBOEMU_CLIENT_PROGRESS_THROTTLE_H_

#include <functional>
#include <optional>
#include <string>

#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace roboemu::client {

// The source of the current time; absl::Now, or a fake one in tests.
using Clock = std::function<absl::Time()>;

// Lets through the first line offered, then at most one per `interval`,
// and at the end the last line if it was held back. Not thread-safe.
class ProgressThrottle {
 public:
  explicit ProgressThrottle(absl::Duration interval = absl::Seconds(1),
                            Clock clock = absl::Now);

  // Returns `line` when it is due (at least `interval` after the last line
  // let through); otherwise keeps it as the pending last line.
  std::optional<std::string> Offer(std::string line);

  // Returns the pending line, if the last one offered was held back.
  std::optional<std::string> Finish();

 private:
  // Constant after construction.
  const absl::Duration interval_;
  const Clock clock_;

  absl::Time last_ = absl::InfinitePast();
  std::optional<std::string> pending_;
};

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_PROGRESS_THROTTLE_H_

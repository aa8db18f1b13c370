// Random ids for jobs and models ("job-3f2a..."): unique across replicas
// sharing a store without coordination.
#ifndef ROBOEMU_SERVER_ID_GENERATOR_H_
#define ROBOEMU_SERVER_ID_GENERATOR_H_

#include <cstdint>
#include <random>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"

namespace roboemu::server {

// Thread-safe.
class IdGenerator {
 public:
  IdGenerator()
      : rng_((static_cast<uint64_t>(std::random_device()()) << 32) ^
             static_cast<uint64_t>(absl::GetCurrentTimeNanos())) {}

  // Returns prefix + "-" + 16 random hex digits.
  std::string Next(absl::string_view prefix) ABSL_LOCKS_EXCLUDED(mu_) {
    absl::MutexLock lock(&mu_);
    return absl::StrFormat("%s-%016x", prefix, rng_());
  }

 private:
  absl::Mutex mu_;
  std::mt19937_64 rng_ ABSL_GUARDED_BY(mu_);
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_ID_GENERATOR_H_

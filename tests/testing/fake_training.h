// A stand-in for training, for tests of the job manager: one curve point
// per cycle, checkpoints "ckpt:<cycle>", and controls to hold, pace or
// fail a job.
#ifndef ROBOEMU_TESTS_TESTING_FAKE_TRAINING_H_
#define ROBOEMU_TESTS_TESTING_FAKE_TRAINING_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "server/job_manager.h"

namespace roboemu::testing {

// A job whose seed is held waits before each cycle (after the first
// HoldAfter ones) until Release() or a stop; seed 666 fails. Records the
// seeds in start order, each run's resume_from and the peak number of runs
// at once. The result's network has the emulator's widths and the job's
// hidden units, every weight 0.01. Thread-safe.
class FakeTraining {
 public:
  // The train function; `this` must outlive the manager that calls it.
  server::TrainFunction Function();

  void Hold(uint64_t seed) ABSL_LOCKS_EXCLUDED(mu_);
  void Release() ABSL_LOCKS_EXCLUDED(mu_);
  // Held jobs run their first `cycles` cycles before waiting.
  void HoldAfter(int64_t cycles) ABSL_LOCKS_EXCLUDED(mu_);
  // Every cycle of every job takes at least `per_cycle`.
  void Pace(absl::Duration per_cycle) ABSL_LOCKS_EXCLUDED(mu_);

  // The resume_from of each run, in start order.
  std::vector<std::string> resumed_from() ABSL_LOCKS_EXCLUDED(mu_);
  std::vector<uint64_t> started() ABSL_LOCKS_EXCLUDED(mu_);
  // Waits (10 s at most) until `count` jobs are inside the training
  // function: a claimed job is RUNNING in the store a moment before.
  void WaitUntilTraining(int count) ABSL_LOCKS_EXCLUDED(mu_);
  int peak_running() ABSL_LOCKS_EXCLUDED(mu_);

 private:
  absl::StatusOr<TrainingResult> Train(const server::ResolvedJob& job,
                                       const TrainingHooks& hooks)
      ABSL_LOCKS_EXCLUDED(mu_);
  bool IsHeld(uint64_t seed) ABSL_LOCKS_EXCLUDED(mu_);
  int64_t hold_after() ABSL_LOCKS_EXCLUDED(mu_);
  absl::Duration per_cycle() ABSL_LOCKS_EXCLUDED(mu_);

  absl::Mutex mu_;
  int64_t hold_after_ ABSL_GUARDED_BY(mu_) = 0;
  absl::Duration per_cycle_ ABSL_GUARDED_BY(mu_) = absl::ZeroDuration();
  std::vector<std::string> resumed_from_ ABSL_GUARDED_BY(mu_);
  std::vector<uint64_t> held_ ABSL_GUARDED_BY(mu_);
  std::vector<uint64_t> started_ ABSL_GUARDED_BY(mu_);
  int running_ ABSL_GUARDED_BY(mu_) = 0;
  int peak_running_ ABSL_GUARDED_BY(mu_) = 0;
};

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_FAKE_TRAINING_H_

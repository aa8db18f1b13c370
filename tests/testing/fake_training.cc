#include "tests/testing/fake_training.h"

#include <algorithm>
#include <atomic>

#include "absl/status/status.h"
#include "absl/time/clock.h"
#include "core/emulator/emulator_spec.h"

namespace roboemu::testing {

server::TrainFunction FakeTraining::Function() {
  return [this](const server::ResolvedJob& job, ThreadPool*,
                const TrainingHooks& hooks) { return Train(job, hooks); };
}

absl::StatusOr<TrainingResult> FakeTraining::Train(
    const server::ResolvedJob& job, const TrainingHooks& hooks) {
  const EmulatorSpec& spec = job.spec;
  const TrainingOptions& options = job.options;
  const std::atomic<bool>* stop = hooks.stop;
  // A fake checkpoint is "ckpt:<cycle>"; resuming continues after it.
  int64_t first_cycle = 1;
  if (!hooks.resume_from.empty()) {
    first_cycle = std::stoll(hooks.resume_from.substr(5)) + 1;
  }
  {
    absl::MutexLock lock(&mu_);
    started_.push_back(options.seed);
    resumed_from_.push_back(hooks.resume_from);
    ++running_;
    peak_running_ = std::max(peak_running_, running_);
  }
  auto done = [this] {
    absl::MutexLock lock(&mu_);
    --running_;
  };
  if (options.seed == 666) {
    done();
    return absl::InternalError("fake training failed");
  }
  TrainingResult result;
  result.stop_reason = StopReason::kMaxCycles;
  for (int64_t cycle = first_cycle; cycle <= options.max_cycles; ++cycle) {
    while (cycle > hold_after() && IsHeld(options.seed) && !stop->load()) {
      absl::SleepFor(absl::Milliseconds(1));
    }
    if (const absl::Duration pace = per_cycle(); pace > absl::ZeroDuration()) {
      absl::SleepFor(pace);
    }
    if (stop->load()) {
      result.stop_reason = StopReason::kStopRequested;
      break;
    }
    CycleReport point;
    point.cycle = cycle;
    point.train_rms_pct = 100.0 / cycle;
    point.test_rms_pct = 110.0 / cycle;
    hooks.progress(point);
    result.cycles = cycle;
    result.curve.push_back(point);
    if (options.checkpoint_every > 0 && cycle % options.checkpoint_every == 0) {
      hooks.checkpoint(cycle, "ckpt:" + std::to_string(cycle));
    }
  }
  const int in = NumInputs(spec), out = NumOutputs(spec);
  const int hidden = options.hidden_units;
  result.network.num_inputs = in;
  result.network.hidden_units = hidden;
  result.network.num_outputs = out;
  result.network.weights =
      VectorXd::Constant(hidden * in + hidden + out * hidden + out, 0.01);
  result.train_rms_pct = result.cycles > 0 ? 100.0 / result.cycles : 100.0;
  result.test_rms_pct = 1.1 * result.train_rms_pct;
  result.test_rms_pct_per_output = VectorXd::Constant(out, 2.0);
  done();
  return result;
}

void FakeTraining::Hold(uint64_t seed) {
  absl::MutexLock lock(&mu_);
  held_.push_back(seed);
}

void FakeTraining::Release() {
  absl::MutexLock lock(&mu_);
  held_.clear();
}

void FakeTraining::HoldAfter(int64_t cycles) {
  absl::MutexLock lock(&mu_);
  hold_after_ = cycles;
}

void FakeTraining::Pace(absl::Duration per_cycle) {
  absl::MutexLock lock(&mu_);
  per_cycle_ = per_cycle;
}

std::vector<std::string> FakeTraining::resumed_from() {
  absl::MutexLock lock(&mu_);
  return resumed_from_;
}

std::vector<uint64_t> FakeTraining::started() {
  absl::MutexLock lock(&mu_);
  return started_;
}

void FakeTraining::WaitUntilTraining(int count) {
  absl::MutexLock lock(&mu_);
  auto training = [this, count]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return running_ >= count;
  };
  mu_.AwaitWithTimeout(absl::Condition(&training), absl::Seconds(10));
}

int FakeTraining::peak_running() {
  absl::MutexLock lock(&mu_);
  return peak_running_;
}

bool FakeTraining::IsHeld(uint64_t seed) {
  absl::MutexLock lock(&mu_);
  return std::find(held_.begin(), held_.end(), seed) != held_.end();
}

int64_t FakeTraining::hold_after() {
  absl::MutexLock lock(&mu_);
  return hold_after_;
}

absl::Duration FakeTraining::per_cycle() {
  absl::MutexLock lock(&mu_);
  return per_cycle_;
}

}  // namespace roboemu::testing

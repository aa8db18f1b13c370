// Checkpoints of a training run: the whole TrainerState as an opaque byte
// string, so a run can stop and later continue bit for bit (see Train(),
// core/training/trainer.h).
//
// Layout (little-endian): the magic "roboemu-ckpt", a u32 format version, a
// u64 payload length, the payload, then a u64 FNV-1a checksum of everything
// before it. The payload holds the run's identity (the source's sizes and
// every option that shapes the trajectory, by name, plus the seed) and then
// every field of TrainerState; doubles are stored as their bit patterns, the
// Rng as its standard text form. The pattern sets are not stored: Train()
// redraws them from the seed.
#ifndef ROBOEMU_CORE_TRAINING_CHECKPOINT_H_
#define ROBOEMU_CORE_TRAINING_CHECKPOINT_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "core/training/optimizer.h"
#include "core/training/trainer.h"

namespace roboemu {

// The format version EncodeCheckpoint writes and DecodeCheckpoint reads.
inline constexpr uint32_t kCheckpointVersion = 1;

// Returns the checkpoint of `state` for a run of `options` on a source with
// these sizes.
std::string EncodeCheckpoint(const TrainingOptions& options, int num_inputs,
                             int num_outputs, const TrainerState& state);

// Replaces *state with the checkpoint's state. Returns DataLoss if `bytes`
// is truncated or corrupt (bad magic, checksum, lengths, or vectors of a
// size other than num_parameters), InvalidArgument "resume_from: ..." if it
// is of another version or was taken from a run with other sizes or other
// trajectory options (the stopping rules, max_threads, report_every,
// evaluate_test_at_reports and checkpoint_every may differ). *state is
// unchanged on error.
absl::Status DecodeCheckpoint(absl::string_view bytes,
                              const TrainingOptions& options, int num_inputs,
                              int num_outputs, int num_parameters,
                              TrainerState* state);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_TRAINING_CHECKPOINT_H_

// A StartJobRequest resolved against its preset: the emulator, training
// options and encoding a job runs with.
#ifndef ROBOEMU_SERVER_RESOLVED_JOB_H_
#define ROBOEMU_SERVER_RESOLVED_JOB_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/encoding.h"
#include "core/training/trainer.h"
#include "roboemu/v1/trainer.pb.h"

namespace roboemu::server {

struct ResolvedJob {
  EmulatorSpec spec;
  TrainingOptions options;
  EmulatorEncoding encoding;  // options.encoding of the request
  std::string preset;         // empty without one
};

// The preset's emulator, options and encoding (if a preset is named), the
// request's emulator in place of the preset's (if given), then the set
// fields of request.options applied, every field validated and the
// encoding checked against the emulator and algorithm. InvalidArgument
// naming the field by its proto path ("options.hidden_units: ...").
absl::StatusOr<ResolvedJob> ResolveStartJobRequest(
    const v1::StartJobRequest& request);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_RESOLVED_JOB_H_

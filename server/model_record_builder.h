// The model a finished run publishes: its stored emulator text and v1::Model
// metadata.
#ifndef ROBOEMU_SERVER_MODEL_RECORD_BUILDER_H_
#define ROBOEMU_SERVER_MODEL_RECORD_BUILDER_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/training/trainer.h"
#include "server/job_store.h"
#include "server/resolved_job.h"

namespace roboemu::server {

// Returns the model record `model_id` of `job`'s run that ended with
// `result`: the emulator of the job's spec and encoding with the result's
// network, and metadata describing it (DescribeEmulator) with the job's
// display name, algorithm, preset and the result's figures. Its job id and
// creation time are `record`'s id and end time. The error of
// TrainedEmulator::Create if the network does not fit the emulator. A
// controller job's model is its ControllerModel text instead, with kind
// controller and docs/model.md §10's columns.
absl::StatusOr<ModelRecord> BuildModelRecord(const ResolvedJob& job,
                                             const JobRecord& record,
                                             const TrainingResult& result,
                                             std::string model_id);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_MODEL_RECORD_BUILDER_H_

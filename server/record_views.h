// The API views of stored records: a JobRecord as a v1::Job, a ModelRecord
// as its v1::Model metadata.
#ifndef ROBOEMU_SERVER_RECORD_VIEWS_H_
#define ROBOEMU_SERVER_RECORD_VIEWS_H_

#include "absl/status/statusor.h"
#include "roboemu/v1/emulators.pb.h"
#include "roboemu/v1/trainer.pb.h"
#include "server/job_store.h"

namespace roboemu::server {

// Returns the API view of a stored job (DataLoss if its request is corrupt).
absl::StatusOr<v1::Job> JobToProto(const JobRecord& job);
// Returns the stored model's metadata with its id, job and creation time
// (DataLoss if corrupt).
absl::StatusOr<v1::Model> ModelToProto(const ModelRecord& model);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_RECORD_VIEWS_H_

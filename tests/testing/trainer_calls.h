// Trainer (and Emulators) RPCs for tests: each call EXPECTs success (the test
// goes on, with an empty result, when it fails) and bounds its wait.
#ifndef ROBOEMU_TESTS_TESTING_TRAINER_CALLS_H_
#define ROBOEMU_TESTS_TESTING_TRAINER_CALLS_H_

#include <functional>
#include <string>
#include <vector>

#include "absl/time/time.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"

namespace roboemu::testing {

// StartJob; returns the job id.
std::string StartJob(v1::Trainer::Stub* trainer,
                     const v1::StartJobRequest& request);

v1::Job GetJob(v1::Trainer::Stub* trainer, const std::string& id);

// StopJob; returns the job as the server answered.
v1::Job StopJob(v1::Trainer::Stub* trainer, const std::string& id);

// DeleteJob.
void DeleteJob(v1::Trainer::Stub* trainer, const std::string& id);

// Polls GetJob every 10 ms until done(job) or `timeout`; EXPECTs done.
v1::Job WaitUntil(v1::Trainer::Stub* trainer, const std::string& id,
                  const std::function<bool(const v1::Job&)>& done,
                  absl::Duration timeout = absl::Seconds(60));

// WaitUntil the job is in `state`.
v1::Job WaitForState(v1::Trainer::Stub* trainer, const std::string& id,
                     v1::JobState state);

// Runs `request` to SUCCEEDED; returns its model's id.
std::string TrainModel(v1::Trainer::Stub* trainer,
                       const v1::StartJobRequest& request);

// Watches from `from_cycle` to the end of the stream (deadline `timeout`);
// returns the points and stores the final job in *final_job.
std::vector<v1::CurvePoint> Watch(v1::Trainer::Stub* trainer,
                                  const std::string& id, int64_t from_cycle,
                                  v1::Job* final_job,
                                  absl::Duration timeout = absl::Seconds(120));

// ExportModel; returns the model's serialized text.
std::string ExportModel(v1::Emulators::Stub* emulators,
                        const std::string& model_id);

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_TRAINER_CALLS_H_

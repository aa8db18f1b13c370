// Jobs for the fuzz targets that drive a JobManager: a train function that
// returns at once, and a bounded wait for a job's end.
#ifndef ROBOEMU_TESTS_FUZZ_FUZZ_JOBS_H_
#define ROBOEMU_TESTS_FUZZ_FUZZ_JOBS_H_

#include <string>

#include "server/job_manager.h"
#include "server/job_store.h"

namespace roboemu::fuzz {

// Stands in for training: zero weights of the requested shape (the
// encoding's widths), no cycles.
server::TrainFunction UntrainedTraining();

// Waits (60 s at most, else a fuzz check fails) for job `id` to end;
// returns its final record.
server::JobRecord AwaitEnd(server::JobManager& manager, const std::string& id);

}  // namespace roboemu::fuzz

#endif  // ROBOEMU_TESTS_FUZZ_FUZZ_JOBS_H_

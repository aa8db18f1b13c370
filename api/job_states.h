// Predicates over v1::JobState: which states a job can leave, and what a
// client may do with a job in each (proto/roboemu/v1/trainer.proto has the
// state machine).
#ifndef ROBOEMU_API_JOB_STATES_H_
#define ROBOEMU_API_JOB_STATES_H_

#include "roboemu/v1/trainer.pb.h"

namespace roboemu::api {

// True for SUCCEEDED, STOPPED, FAILED and INTERRUPTED: the job will not
// change again unless resumed, and WatchJob ends.
bool IsTerminal(v1::JobState state);
// True for QUEUED and RUNNING: the job is the server's to run, and neither
// DeleteJob nor ResumeJob applies.
bool IsActive(v1::JobState state);
// True for INTERRUPTED, the one state ResumeJob accepts.
bool IsResumable(v1::JobState state);

}  // namespace roboemu::api

#endif  // ROBOEMU_API_JOB_STATES_H_

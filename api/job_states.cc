#include "api/job_states.h"

namespace roboemu::api {

bool IsTerminal(v1::JobState state) {
  return state == v1::JOB_STATE_SUCCEEDED || state == v1::JOB_STATE_STOPPED ||
         state == v1::JOB_STATE_FAILED || state == v1::JOB_STATE_INTERRUPTED;
}

bool IsActive(v1::JobState state) {
  return state == v1::JOB_STATE_QUEUED || state == v1::JOB_STATE_RUNNING;
}

bool IsResumable(v1::JobState state) {
  return state == v1::JOB_STATE_INTERRUPTED;
}

}  // namespace roboemu::api

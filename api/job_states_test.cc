#include "api/job_states.h"

#include "gtest/gtest.h"

namespace roboemu::api {
namespace {

TEST(JobStatesTest, EveryStateIsExactlyActiveOrTerminal) {
  for (v1::JobState state : {v1::JOB_STATE_QUEUED, v1::JOB_STATE_RUNNING}) {
    EXPECT_TRUE(IsActive(state)) << state;
    EXPECT_FALSE(IsTerminal(state)) << state;
    EXPECT_FALSE(IsResumable(state)) << state;
  }
  for (v1::JobState state :
       {v1::JOB_STATE_SUCCEEDED, v1::JOB_STATE_STOPPED, v1::JOB_STATE_FAILED}) {
    EXPECT_TRUE(IsTerminal(state)) << state;
    EXPECT_FALSE(IsActive(state)) << state;
    EXPECT_FALSE(IsResumable(state)) << state;
  }
  EXPECT_TRUE(IsTerminal(v1::JOB_STATE_INTERRUPTED));
  EXPECT_FALSE(IsActive(v1::JOB_STATE_INTERRUPTED));
  EXPECT_TRUE(IsResumable(v1::JOB_STATE_INTERRUPTED));
  EXPECT_FALSE(IsTerminal(v1::JOB_STATE_UNSPECIFIED));
  EXPECT_FALSE(IsActive(v1::JOB_STATE_UNSPECIFIED));
}

}  // namespace
}  // namespace roboemu::api

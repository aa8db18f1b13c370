#include "api/names.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::api {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::testing::ElementsAre;

TEST(JobStateNameTest, NamesEveryStateAndParsesItBack) {
  const struct {
    v1::JobState state;
    const char* name;
  } cases[] = {{v1::JOB_STATE_QUEUED, "queued"},
               {v1::JOB_STATE_RUNNING, "running"},
               {v1::JOB_STATE_SUCCEEDED, "succeeded"},
               {v1::JOB_STATE_STOPPED, "stopped"},
               {v1::JOB_STATE_FAILED, "failed"},
               {v1::JOB_STATE_INTERRUPTED, "interrupted"}};
  for (const auto& c : cases) {
    EXPECT_EQ(JobStateName(c.state), c.name);
    absl::StatusOr<v1::JobState> parsed = JobStateFromName(c.name);
    ASSERT_THAT(parsed, IsOk());
    EXPECT_EQ(*parsed, c.state);
  }
  EXPECT_EQ(JobStateName(v1::JOB_STATE_UNSPECIFIED), "unspecified");
  EXPECT_EQ(JobStateName(static_cast<v1::JobState>(99)), "unspecified");
  EXPECT_THAT(JobStateNames(), ElementsAre("queued", "running", "succeeded",
                                           "stopped", "failed", "interrupted"));
}

TEST(JobStateNameTest, UnknownNameIsInvalidArgumentListingTheNames) {
  EXPECT_THAT(JobStateFromName("RUNNING"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "job state: must be one of queued, running, succeeded, "
                       "stopped, failed, interrupted, got \"RUNNING\""));
  EXPECT_THAT(JobStateFromName(""),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(JobStateFromName("unspecified"),
              StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(StopReasonNameTest, OneSpellingPerReason) {
  EXPECT_EQ(StopReasonName(v1::STOP_REASON_MAX_CYCLES), "max_cycles");
  EXPECT_EQ(StopReasonName(v1::STOP_REASON_TARGET_REACHED), "target_reached");
  EXPECT_EQ(StopReasonName(v1::STOP_REASON_TIME_LIMIT), "time_limit");
  EXPECT_EQ(StopReasonName(v1::STOP_REASON_STOP_REQUESTED), "stop_requested");
  EXPECT_EQ(StopReasonName(v1::STOP_REASON_UNSPECIFIED), "-");
}

TEST(EmulatorKindNameTest, NamesBothKinds) {
  EXPECT_EQ(EmulatorKindName(v1::EMULATOR_KIND_SENSORS), "sensors");
  EXPECT_EQ(EmulatorKindName(v1::EMULATOR_KIND_DYNAMICS), "dynamics");
  EXPECT_EQ(EmulatorKindName(v1::EMULATOR_KIND_UNSPECIFIED), "?");
}

TEST(AlgorithmNameTest, NamesRoundTripAndLmHasALongName) {
  for (v1::Algorithm algorithm :
       {v1::ALGORITHM_ONLINE_FRESH, v1::ALGORITHM_ONLINE_CYCLED,
        v1::ALGORITHM_BATCH, v1::ALGORITHM_RPROP, v1::ALGORITHM_ADAM,
        v1::ALGORITHM_LEVENBERG_MARQUARDT}) {
    absl::StatusOr<v1::Algorithm> parsed =
        AlgorithmFromName(AlgorithmName(algorithm));
    ASSERT_THAT(parsed, IsOk()) << AlgorithmName(algorithm);
    EXPECT_EQ(*parsed, algorithm);
  }
  EXPECT_EQ(AlgorithmName(v1::ALGORITHM_LEVENBERG_MARQUARDT), "lm");
  EXPECT_EQ(AlgorithmName(v1::ALGORITHM_UNSPECIFIED), "unspecified");
  EXPECT_EQ(*AlgorithmFromName("levenberg_marquardt"),
            v1::ALGORITHM_LEVENBERG_MARQUARDT);
  EXPECT_EQ(AlgorithmNames().size(), 7u);
  EXPECT_EQ(AlgorithmNames().at("online_cycled"), v1::ALGORITHM_ONLINE_CYCLED);
  EXPECT_THAT(
      AlgorithmFromName("sgd"),
      StatusIs(absl::StatusCode::kInvalidArgument,
               "algorithm: must be one of adam, batch, levenberg_marquardt, "
               "lm, online_cycled, online_fresh, "
               "rprop, got \"sgd\""));
}

}  // namespace
}  // namespace roboemu::api

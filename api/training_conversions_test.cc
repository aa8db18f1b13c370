#include "api/training_conversions.h"

#include <limits>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::api {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::testing::StartsWith;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// An override changes only the fields it sets.
TEST(EncodingFromProtoTest, OverridesOnlyTheFieldsItSetsAndRoundTrips) {
  EmulatorEncoding base;
  base.form = EmulatorForm::kPerSensor;
  base.heading_cos_sin = true;
  v1::EmulatorEncoding only_relative;
  only_relative.set_relative_obstacles(true);
  auto merged = EncodingFromProto(only_relative, base, "options.encoding");
  ASSERT_THAT(merged, IsOk());
  EXPECT_EQ(merged->form, EmulatorForm::kPerSensor);
  EXPECT_TRUE(merged->heading_cos_sin);
  EXPECT_TRUE(merged->relative_obstacles);
  EXPECT_FALSE(merged->wall_flags);
  v1::EmulatorEncoding flags;
  flags.set_wall_flags(true);
  flags.set_obstacle_flags(true);
  merged = EncodingFromProto(flags, *merged, "options.encoding");
  ASSERT_THAT(merged, IsOk());
  EXPECT_TRUE(merged->relative_obstacles);
  EXPECT_TRUE(merged->wall_flags);
  EXPECT_TRUE(merged->obstacle_flags);

  v1::EmulatorEncoding proto;
  EncodingToProto(*merged, &proto);
  auto back = EncodingFromProto(proto, EmulatorEncoding{}, "");
  ASSERT_THAT(back, IsOk());
  EXPECT_EQ(*back, *merged);
}

TEST(EncodingFromProtoTest, EveryFormRoundTrips) {
  const struct {
    v1::EmulatorForm proto;
    EmulatorForm form;
  } forms[] = {
      {v1::EMULATOR_FORM_WHOLE_VEHICLE, EmulatorForm::kWholeVehicle},
      {v1::EMULATOR_FORM_PER_SENSOR, EmulatorForm::kPerSensor},
      {v1::EMULATOR_FORM_PER_SENSOR_SPLIT, EmulatorForm::kPerSensorSplit},
  };
  for (const auto& f : forms) {
    v1::EmulatorEncoding proto;
    proto.set_form(f.proto);
    auto e = EncodingFromProto(proto, EmulatorEncoding{}, "options.encoding");
    ASSERT_THAT(e, IsOk());
    EXPECT_EQ(e->form, f.form);
    v1::EmulatorEncoding back;
    EncodingToProto(*e, &back);
    EXPECT_EQ(back.form(), f.proto);
  }
}

TEST(TrainingOptionsFromProtoTest, AppliesSetFieldsAndNamesBadOnesByPath) {
  TrainingOptions base;
  base.hidden_units = 7;
  v1::TrainingOptions proto;
  proto.set_algorithm(v1::ALGORITHM_RPROP);
  proto.set_max_cycles(12);
  auto options = TrainingOptionsFromProto(proto, base, "options");
  ASSERT_THAT(options, IsOk());
  EXPECT_EQ(options->algorithm, Algorithm::kRprop);
  EXPECT_EQ(options->max_cycles, 12);
  EXPECT_EQ(options->hidden_units, 7);  // unset: the base's
  proto.set_algorithm(static_cast<v1::Algorithm>(42));
  EXPECT_THAT(TrainingOptionsFromProto(proto, base, "options"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "options.algorithm: unknown value 42"));
  proto.set_algorithm(v1::ALGORITHM_ADAM);
  proto.set_adam_beta1(kNaN);
  EXPECT_THAT(TrainingOptionsFromProto(proto, base, "job.options"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("job.options.adam_beta1: must be finite")));
}

TEST(AlgorithmToProtoTest, EveryAlgorithmHasItsOwnValue) {
  EXPECT_EQ(AlgorithmToProto(Algorithm::kOnlineFresh),
            v1::ALGORITHM_ONLINE_FRESH);
  EXPECT_EQ(AlgorithmToProto(Algorithm::kOnlineCycled),
            v1::ALGORITHM_ONLINE_CYCLED);
  EXPECT_EQ(AlgorithmToProto(Algorithm::kBatch), v1::ALGORITHM_BATCH);
  EXPECT_EQ(AlgorithmToProto(Algorithm::kRprop), v1::ALGORITHM_RPROP);
  EXPECT_EQ(AlgorithmToProto(Algorithm::kAdam), v1::ALGORITHM_ADAM);
  EXPECT_EQ(AlgorithmToProto(Algorithm::kLevenbergMarquardt),
            v1::ALGORITHM_LEVENBERG_MARQUARDT);
}

TEST(StopReasonToProtoTest, EveryReasonHasItsOwnValue) {
  EXPECT_EQ(StopReasonToProto(StopReason::kMaxCycles),
            v1::STOP_REASON_MAX_CYCLES);
  EXPECT_EQ(StopReasonToProto(StopReason::kTargetReached),
            v1::STOP_REASON_TARGET_REACHED);
  EXPECT_EQ(StopReasonToProto(StopReason::kTimeLimit),
            v1::STOP_REASON_TIME_LIMIT);
  EXPECT_EQ(StopReasonToProto(StopReason::kStopRequested),
            v1::STOP_REASON_STOP_REQUESTED);
}

}  // namespace
}  // namespace roboemu::api

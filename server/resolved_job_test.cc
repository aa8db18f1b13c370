#include "server/resolved_job.h"

#include <limits>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::testing::StartsWith;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

v1::StartJobRequest ValidRequest() {
  v1::StartJobRequest request;
  request.set_preset("en1v4");
  request.mutable_options()->set_hidden_units(10);
  request.mutable_options()->set_max_cycles(50);
  return request;
}

// Expects InvalidArgument whose message starts with `field` + ":".
void ExpectRejects(const v1::StartJobRequest& request,
                   const std::string& field) {
  EXPECT_THAT(
      ResolveStartJobRequest(request),
      StatusIs(absl::StatusCode::kInvalidArgument, StartsWith(field + ":")))
      << request.ShortDebugString();
}

TEST(ResolveStartJobRequestTest, PresetWithOverrides) {
  auto job = ResolveStartJobRequest(ValidRequest());
  ASSERT_THAT(job, IsOk());
  EXPECT_EQ(job->preset, "en1v4");
  EXPECT_EQ(job->spec.name, "en1");
  EXPECT_EQ(job->options.algorithm, Algorithm::kBatch);
  EXPECT_EQ(job->options.hidden_units, 10);
  EXPECT_EQ(job->options.max_cycles, 50);
  EXPECT_EQ(job->options.max_threads, 0);
  v1::StartJobRequest shared = ValidRequest();
  shared.mutable_options()->set_max_threads(1);
  auto share = ResolveStartJobRequest(shared);
  ASSERT_THAT(share, IsOk());
  EXPECT_EQ(share->options.max_threads, 1);
}

TEST(ResolveStartJobRequestTest, UnsetOverridesKeepThePresetValues) {
  v1::StartJobRequest request;
  request.set_preset("en1v4");
  auto with_preset = ResolveStartJobRequest(request);
  ASSERT_THAT(with_preset, IsOk());
  request.mutable_options()->set_seed(with_preset->options.seed + 1);
  auto overridden = ResolveStartJobRequest(request);
  ASSERT_THAT(overridden, IsOk());
  EXPECT_EQ(overridden->options.seed, with_preset->options.seed + 1);
  EXPECT_EQ(overridden->options.hidden_units,
            with_preset->options.hidden_units);
  EXPECT_EQ(overridden->options.learning_rate_hidden,
            with_preset->options.learning_rate_hidden);
}

TEST(ResolveStartJobRequestTest, StandardEmulatorWithoutPresetUsesDefaults) {
  v1::StartJobRequest request;
  request.set_standard_emulator("dyn1");
  auto job = ResolveStartJobRequest(request);
  ASSERT_THAT(job, IsOk());
  EXPECT_EQ(job->spec.kind, EmulatorKind::kDynamics);
  EXPECT_EQ(job->options.hidden_units, TrainingOptions().hidden_units);
  EXPECT_TRUE(job->preset.empty());
}

TEST(ResolveStartJobRequestTest, CustomEmulatorOverridesItsBase) {
  v1::StartJobRequest request;
  v1::EmulatorSpec* spec = request.mutable_custom_emulator();
  spec->set_base("en4");
  spec->set_name("narrow");
  spec->mutable_vehicle()->set_width(0.8);
  spec->mutable_vehicle()->set_front_sensors(3);
  spec->mutable_x()->set_lo(1.0);
  spec->mutable_x()->set_hi(2.0);
  spec->set_num_obstacles(1);
  auto job = ResolveStartJobRequest(request);
  ASSERT_THAT(job, IsOk());
  EXPECT_EQ(job->spec.name, "narrow");
  EXPECT_EQ(job->spec.vehicle.width, 0.8);
  EXPECT_EQ(job->spec.vehicle.front_sensors, 3);
  EXPECT_EQ(job->spec.vehicle.dist_axle_rear, VehicleGeometry().dist_axle_rear);
  EXPECT_EQ(job->spec.x.lo, 1.0);
  EXPECT_EQ(job->spec.x.hi, 2.0);
  EXPECT_EQ(job->spec.num_obstacles, 1);
  EXPECT_EQ(job->spec.environment.walls.size(), 2u);  // en4 is the L
}

TEST(ResolveStartJobRequestTest, RejectsEachInvalidFieldByItsPath) {
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_options()->set_hidden_units(0);
    EXPECT_THAT(ResolveStartJobRequest(r),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         "options.hidden_units: must be in [1, 4096], got 0"));
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_options()->set_training_patterns(-5);
    ExpectRejects(r, "options.training_patterns");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_options()->set_learning_rate_hidden(kNaN);
    ExpectRejects(r, "options.learning_rate_hidden");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_options()->set_max_seconds(kInf);
    ExpectRejects(r, "options.max_seconds");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_options()->set_max_threads(-1);
    ExpectRejects(r, "options.max_threads");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_options()->set_algorithm(static_cast<v1::Algorithm>(42));
    ExpectRejects(r, "options.algorithm");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.set_preset("en1v99");
    ExpectRejects(r, "preset");
  }
  {
    v1::StartJobRequest r;
    ExpectRejects(r, "emulator");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.set_standard_emulator("en9");
    ExpectRejects(r, "standard_emulator");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_custom_emulator()->set_base("en9");
    ExpectRejects(r, "custom_emulator.base");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_custom_emulator()->mutable_vehicle()->set_width(-1);
    ExpectRejects(r, "custom_emulator.vehicle.width");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_custom_emulator()->mutable_vehicle()->set_sensor_range(kNaN);
    ExpectRejects(r, "custom_emulator.vehicle.sensor_range");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_custom_emulator()->set_num_obstacles(17);
    ExpectRejects(r, "custom_emulator.num_obstacles");
  }
  {
    // en2 has no obstacle region; an obstacle needs one.
    v1::StartJobRequest r = ValidRequest();
    r.mutable_custom_emulator()->set_base("en2");
    r.mutable_custom_emulator()->set_num_obstacles(1);
    ExpectRejects(r, "custom_emulator.obstacle_x");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_custom_emulator()->mutable_y()->set_lo(3);
    r.mutable_custom_emulator()->mutable_y()->set_hi(1);
    ExpectRejects(r, "custom_emulator.y");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    v1::Wall* wall =
        r.mutable_custom_emulator()->mutable_environment()->add_walls();
    wall->mutable_normal()->set_x(2.0);
    ExpectRejects(r, "custom_emulator.environment.walls[0].normal");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_custom_emulator()->mutable_environment()->set_name("maze");
    ExpectRejects(r, "custom_emulator.environment.name");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_custom_emulator()->set_base("dyn1");
    r.mutable_custom_emulator()->mutable_dynamics()->set_steer_scale(1.0);
    ExpectRejects(r, "custom_emulator.dynamics.steer_scale");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_custom_emulator()->set_base("dyn1");
    r.mutable_custom_emulator()->set_zero_angle_probability(1.5);
    ExpectRejects(r, "custom_emulator.zero_angle_probability");
  }
}

TEST(ResolveStartJobRequestTest, MapsDepthCheckpointsAndEncoding) {
  v1::StartJobRequest r;
  r.set_preset("en3v1");
  r.mutable_options()->set_algorithm(v1::ALGORITHM_ADAM);
  r.mutable_options()->set_hidden_layers(2);
  r.mutable_options()->set_checkpoint_every(500);
  v1::EmulatorEncoding* e = r.mutable_options()->mutable_encoding();
  e->set_form(v1::EMULATOR_FORM_PER_SENSOR);
  e->set_relative_obstacles(true);
  auto job = ResolveStartJobRequest(r);
  ASSERT_THAT(job, IsOk());
  EXPECT_EQ(job->options.hidden_layers, 2);
  EXPECT_EQ(job->options.checkpoint_every, 500);
  EXPECT_EQ(job->encoding.form, EmulatorForm::kPerSensor);
  EXPECT_TRUE(job->encoding.relative_obstacles);
  EXPECT_FALSE(job->encoding.heading_cos_sin);  // unset: the base's

  // Unset everything: the seed's encoding, one layer, no checkpoints.
  v1::StartJobRequest plain;
  plain.set_preset("en3v1");
  auto seed = ResolveStartJobRequest(plain);
  ASSERT_THAT(seed, IsOk());
  EXPECT_TRUE(IsSeedEncoding(seed->encoding));
  EXPECT_EQ(seed->options.hidden_layers, 1);
  EXPECT_EQ(seed->options.checkpoint_every, 0);
}

TEST(ResolveStartJobRequestTest, RejectsBadDepthCheckpointsAndEncodings) {
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_options()->set_hidden_layers(7);
    ExpectRejects(r, "options.hidden_layers");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_options()->set_checkpoint_every(-1);
    ExpectRejects(r, "options.checkpoint_every");
  }
  {
    v1::StartJobRequest r = ValidRequest();
    r.mutable_options()->mutable_encoding()->set_form(
        static_cast<v1::EmulatorForm>(9));
    EXPECT_THAT(ResolveStartJobRequest(r),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         "options.encoding.form: unknown value 9"));
  }
  {
    // The straight flag is for dynamics; en1v4 emulates sensors.
    v1::StartJobRequest r = ValidRequest();
    r.mutable_options()->mutable_encoding()->set_straight_flag(true);
    ExpectRejects(r, "options.encoding.straight_flag");
  }
  {
    // Flags are for one beam per column: en3v1 is whole-vehicle.
    v1::StartJobRequest r;
    r.set_preset("en3v1");
    r.mutable_options()->set_algorithm(v1::ALGORITHM_ADAM);
    r.mutable_options()->mutable_encoding()->set_obstacle_flags(true);
    ExpectRejects(r, "options.encoding.obstacle_flags");
    r.mutable_options()->mutable_encoding()->set_form(
        v1::EMULATOR_FORM_PER_SENSOR);
    EXPECT_THAT(ResolveStartJobRequest(r), IsOk());
    r.set_preset("en1v10");  // no other vehicle
    ExpectRejects(r, "options.encoding.obstacle_flags");
  }
  {
    v1::StartJobRequest r;
    r.set_preset("dyn1v1");
    r.mutable_options()->mutable_encoding()->set_wall_flags(true);
    ExpectRejects(r, "options.encoding.wall_flags");
  }
  {
    v1::StartJobRequest r;
    r.set_preset("dyn1v1");
    r.mutable_options()->mutable_encoding()->set_form(
        v1::EMULATOR_FORM_PER_SENSOR);
    ExpectRejects(r, "options.encoding.form");
  }
  {
    v1::StartJobRequest r;
    r.set_preset("en1v1");  // online on fresh patterns
    r.mutable_options()->mutable_encoding()->set_form(
        v1::EMULATOR_FORM_PER_SENSOR);
    ExpectRejects(r, "options.encoding.form");
  }
}

}  // namespace
}  // namespace roboemu::server

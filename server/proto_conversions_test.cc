#include "server/proto_conversions.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/nn/network.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::testing::HasSubstr;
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

TEST(CheckFiniteTest, NamesNestedAndRepeatedFields) {
  v1::SimulateSensorsRequest request;
  request.add_scenes();
  v1::Scene* scene = request.add_scenes();
  scene->add_obstacles();
  scene->add_obstacles()->set_theta(kNaN);
  EXPECT_THAT(
      CheckFinite(request, ""),
      StatusIs(absl::StatusCode::kInvalidArgument,
               StartsWith("scenes[1].obstacles[1].theta: must be finite")));
  EXPECT_THAT(CheckFinite(v1::SimulateSensorsRequest(), ""), IsOk());
}

TEST(MatrixFromRowsTest, RejectsWrongWidthAndNonFiniteNamingTheRow) {
  google::protobuf::RepeatedPtrField<v1::Row> rows;
  for (int r = 0; r < 2; ++r) {
    v1::Row* row = rows.Add();
    for (int c = 0; c < 3; ++c) row->add_values(r * 10 + c);
  }
  auto matrix = MatrixFromRows(rows, 3, "inputs");
  ASSERT_THAT(matrix, IsOk());
  EXPECT_EQ(matrix->rows(), 2);
  EXPECT_EQ((*matrix)(1, 2), 12.0);
  rows.Mutable(1)->add_values(1.0);
  EXPECT_THAT(MatrixFromRows(rows, 3, "inputs"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "inputs[1]: must have 3 values, got 4"));
  rows.Mutable(1)->mutable_values()->RemoveLast();
  rows.Mutable(0)->set_values(2, kInf);
  EXPECT_THAT(MatrixFromRows(rows, 3, "inputs"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("inputs[0].values[2]: must be finite")));
}

TEST(ControlFromProtoTest, NamesTheControl) {
  v1::Control control;
  control.set_go(2);
  control.set_turn(1);
  EXPECT_THAT(ControlFromProto(control, DynamicsOptions(), "controls[3]"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("controls[3].go: must be 0 or 1, got 2")));
  control.set_go(1);
  control.set_angle(5.0);
  EXPECT_THAT(ControlFromProto(control, DynamicsOptions(), "controls[3]"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("controls[3].angle")));
}

TEST(EnvironmentFromProtoTest, DefaultsToTheStraightWall) {
  auto env = EnvironmentFromProto(v1::Environment(), "environment");
  ASSERT_THAT(env, IsOk());
  ASSERT_EQ(env->walls.size(), 1u);
  // docs/model.md §3: a = (0, 1), b = WT = 0.5.
  EXPECT_EQ(env->walls[0].normal.x, 0.0);
  EXPECT_EQ(env->walls[0].normal.y, 1.0);
  EXPECT_EQ(env->walls[0].offset, 0.5);
  v1::Environment open;
  open.set_name("open");
  EXPECT_TRUE(EnvironmentFromProto(open, "environment")->walls.empty());
}

TEST(VehicleRoundTripTest, ToProtoAndBackIsIdentity) {
  VehicleGeometry vehicle;
  vehicle.width = 1.25;
  vehicle.rear_sensors = 2;
  v1::VehicleGeometry proto;
  VehicleToProto(vehicle, &proto);
  auto back = VehicleFromProto(proto, VehicleGeometry(), "vehicle");
  ASSERT_THAT(back, IsOk());
  EXPECT_EQ(back->width, 1.25);
  EXPECT_EQ(back->rear_sensors, 2);
  EXPECT_EQ(back->dist_axle_front, vehicle.dist_axle_front);
}

TEST(EmulatorSpecRoundTripTest, ToProtoAndBackIsIdentity) {
  auto spec = StandardEmulatorSpec("en3");
  ASSERT_THAT(spec, IsOk());
  v1::EmulatorSpec proto;
  EmulatorSpecToProto(*spec, &proto);
  proto.set_base("en3");
  auto back = EmulatorSpecFromProto(proto, "spec");
  ASSERT_THAT(back, IsOk());
  EXPECT_EQ(back->num_obstacles, spec->num_obstacles);
  EXPECT_EQ(back->obstacle_y.hi, spec->obstacle_y.hi);
  EXPECT_EQ(back->environment.walls.size(), spec->environment.walls.size());
  EXPECT_EQ(back->wall_thickness, spec->wall_thickness);
}

TEST(PageTokenTest, RoundTripsAndRejectsGarbage) {
  const absl::Time t = absl::FromUnixMicros(1234567);
  auto cursor =
      CursorFromPageToken(CursorToPageToken(t, "job-1/x"), "page_token");
  ASSERT_THAT(cursor, IsOk());
  EXPECT_EQ(cursor->create_time, t);
  EXPECT_EQ(cursor->id, "job-1/x");
  EXPECT_THAT(
      CursorFromPageToken("garbage", "page_token"),
      StatusIs(absl::StatusCode::kInvalidArgument, StartsWith("page_token:")));
}

TEST(TimeTest, TimestampRoundTripAndUnset) {
  google::protobuf::Timestamp ts;
  TimeToProto(absl::FromUnixMicros(-1500001), &ts);
  EXPECT_EQ(ts.seconds(), -2);
  EXPECT_EQ(ts.nanos(), 499999000);
  EXPECT_EQ(TimeFromProto(ts), absl::FromUnixMicros(-1500001));
  TimeToProto(absl::InfinitePast(), &ts);
  EXPECT_EQ(ts.seconds(), 0);
  EXPECT_EQ(TimeFromProto(ts), absl::InfinitePast());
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

  // An override changes only the fields it sets.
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

TEST(NetworkShapeToProtoTest, ReportsQueryWidthsShapeAndEncoding) {
  EmulatorEncoding encoding;
  encoding.form = EmulatorForm::kPerSensor;
  encoding.heading_cos_sin = true;
  NetworkWeights net;
  net.num_inputs = 4;
  net.hidden_units = 3;
  net.num_outputs = 1;
  net.hidden_layers = 2;
  net.weights = VectorXd::Constant(NumNetworkParameters(4, 3, 1, 2), 0.1);
  auto emulator =
      TrainedEmulator::Create(*StandardEmulatorSpec("en1"), encoding, net);
  ASSERT_THAT(emulator, IsOk());
  v1::Model model;
  NetworkShapeToProto(**emulator, &model);
  EXPECT_EQ(model.num_inputs(), 3);
  EXPECT_EQ(model.num_outputs(), 34);
  EXPECT_EQ(model.network_inputs(), 4);
  EXPECT_EQ(model.network_outputs(), 1);
  EXPECT_EQ(model.hidden_units(), 3);
  EXPECT_EQ(model.hidden_layers(), 2);
  EXPECT_EQ(model.encoding().form(), v1::EMULATOR_FORM_PER_SENSOR);
  EXPECT_TRUE(model.encoding().heading_cos_sin());
  EXPECT_TRUE(model.encoding().has_relative_obstacles());
  EXPECT_FALSE(model.encoding().relative_obstacles());
}

}  // namespace
}  // namespace roboemu::server

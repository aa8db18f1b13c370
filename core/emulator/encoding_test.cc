#include "core/emulator/encoding.h"

#include <cmath>
#include <vector>

#include "core/base/geometry.h"
#include "core/base/random.h"
#include "core/emulator/scaling.h"
#include "core/world/dynamics.h"
#include "core/world/sensors.h"
#include "core/world/vehicle.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

using ::testing::HasSubstr;

EmulatorSpec Spec(const char* name) { return *StandardEmulatorSpec(name); }

EmulatorEncoding Encoding(EmulatorForm form, bool cos_sin, bool relative) {
  EmulatorEncoding e;
  e.form = form;
  e.heading_cos_sin = cos_sin;
  e.relative_obstacles = relative;
  return e;
}

// Per-sensor, cos/sin, relative obstacles (when there are any), and every
// flag that applies.
EmulatorEncoding Flagged(const char* spec_name) {
  const bool obstacles = Spec(spec_name).num_obstacles > 0;
  EmulatorEncoding e = Encoding(EmulatorForm::kPerSensor, true, obstacles);
  e.wall_flags = true;
  e.obstacle_flags = obstacles;
  return e;
}

// (x - mid) / half for the range [lo, hi].
double Scaled(double x, double lo, double hi) {
  return (x - 0.5 * (lo + hi)) / (0.5 * (hi - lo));
}

TEST(EncodingTest, DefaultIsTheSeedEncoding) {
  EXPECT_TRUE(IsSeedEncoding(EmulatorEncoding{}));
  EmulatorEncoding e;
  e.heading_cos_sin = true;
  EXPECT_FALSE(IsSeedEncoding(e));
  EXPECT_NE(e, EmulatorEncoding{});
  EXPECT_EQ(DescribeEncoding(EmulatorEncoding{}), "seed encoding");
  EXPECT_EQ(DescribeEncoding(Encoding(EmulatorForm::kPerSensor, true, true)),
            "per-sensor, cos/sin headings, relative obstacles");
}

// The seed's encoding gives exactly the seed's scaled inputs, bit for bit.
TEST(EncodingTest, SeedEncodingReproducesInputScaling) {
  for (const char* name : {"en1", "en3", "dyn1"}) {
    const EmulatorSpec spec = Spec(name);
    auto encoder = FeatureEncoder::Create(spec, EmulatorEncoding{});
    ASSERT_TRUE(encoder.ok()) << encoder.status();
    EXPECT_EQ(encoder->num_features(), NumInputs(spec)) << name;
    EXPECT_EQ(encoder->num_network_outputs(), NumOutputs(spec)) << name;
    EXPECT_EQ(encoder->columns_per_scene(), 1) << name;
    MatrixXd physical(NumInputs(spec), 5);
    Rng rng(7);
    const LinearScaling seed = InputScaling(spec);
    for (int i = 0; i < physical.rows(); ++i) {
      for (int p = 0; p < physical.cols(); ++p) {
        physical(i, p) = Uniform(rng, seed.lo()[i], seed.hi()[i]);
      }
    }
    MatrixXd features;
    encoder->Encode(physical, &features);
    EXPECT_EQ(features, seed.ToScaled(physical)) << name;
  }
}

TEST(EncodingTest, FeatureCounts) {
  struct Case {
    const char* spec;
    EmulatorEncoding encoding;
    int features, outputs, columns;
  };
  EmulatorEncoding flag;
  flag.straight_flag = true;
  const std::vector<Case> cases = {
      {"en1", Encoding(EmulatorForm::kWholeVehicle, true, false), 4, 34, 1},
      {"en1", Encoding(EmulatorForm::kPerSensor, true, false), 4, 1, 34},
      {"en1", Encoding(EmulatorForm::kPerSensor, false, false), 3, 1, 34},
      {"en3", Encoding(EmulatorForm::kWholeVehicle, false, false), 6, 34, 1},
      {"en3", Encoding(EmulatorForm::kWholeVehicle, true, false), 8, 34, 1},
      {"en3", Encoding(EmulatorForm::kWholeVehicle, false, true), 7, 34, 1},
      {"en3", Encoding(EmulatorForm::kPerSensor, true, true), 8, 1, 34},
      {"en3", Encoding(EmulatorForm::kPerSensor, false, true), 7, 1, 34},
      {"dyn1", flag, 4, 3, 1},
      {"en1", Flagged("en1"), 5, 1, 34},
      {"en2", Flagged("en2"), 6, 1, 34},
      {"en3", Flagged("en3"), 17, 1, 34},  // 4 + 4 relative + 1 + 8
      {"en4", Flagged("en4"), 18, 1, 34},
      // The split form: the per-sensor features, two outputs.
      {"en3", Encoding(EmulatorForm::kPerSensorSplit, true, true), 8, 2, 34},
      {"en4", Encoding(EmulatorForm::kPerSensorSplit, false, true), 7, 2, 34},
  };
  for (const Case& c : cases) {
    auto encoder = FeatureEncoder::Create(Spec(c.spec), c.encoding);
    ASSERT_TRUE(encoder.ok()) << encoder.status();
    EXPECT_EQ(encoder->num_features(), c.features)
        << c.spec << " " << DescribeEncoding(c.encoding);
    EXPECT_EQ(encoder->num_network_outputs(), c.outputs) << c.spec;
    EXPECT_EQ(encoder->columns_per_scene(), c.columns) << c.spec;
  }
}

// en3's features, relative encoding, of the scene worked by hand below: the
// vehicle at (1, 2, pi/2), the other vehicle at (4, 0.5, 0.25).
MatrixXd EncodeHandScene(EmulatorForm form) {
  auto encoder =
      FeatureEncoder::Create(Spec("en3"), Encoding(form, true, true));
  EXPECT_TRUE(encoder.ok()) << encoder.status();
  if (!encoder.ok()) return MatrixXd();
  VectorXd scene(6);
  scene << 1.0, 2.0, kPi / 2, 4.0, 0.5, 0.25;
  MatrixXd features;
  encoder->Encode(scene, &features);
  return features;
}

// Sensor 0 (right face, rearmost) of en3's vehicle at (1, 2, pi/2), the
// other vehicle at (4, 0.5, 0.25), worked by hand.
TEST(EncodingTest, PerSensorRelativeFeaturesByHand) {
  const MatrixXd features = EncodeHandScene(EmulatorForm::kPerSensor);
  ASSERT_EQ(features.rows(), 8);
  ASSERT_EQ(features.cols(), 34);
  // Body position (-2 + sep/2, -0.5), sep = 2.5 / 12, beam (0, -1). Heading
  // pi/2 turns body (u, v) into world (-v, u): the sensor sits at
  // (1 + 0.5, 2 - 2 + sep/2) and looks along +x (beam angle 0).
  const double sep = 2.5 / 12;
  const double px = 1.5, py = sep / 2;
  // Obstacle relative to the sensor, beam frame = world frame here.
  const double along = 4.0 - px, across = 0.5 - py;
  // The farthest sensor from the axle centre: the rear corners' (-2, +-0.4).
  const double reach = std::hypot(2.0, 0.4);
  const double rel = std::hypot(6 + reach, 4.5 + reach);
  const double expected[8] = {
      Scaled(px, -reach, 6 + reach),
      Scaled(py, -reach, 4.5 + reach),
      1.0,  // cos(beam angle 0)
      0.0,  // sin
      Scaled(along, -rel, rel),
      Scaled(across, -rel, rel),
      std::cos(0.25),  // obstacle heading - beam heading = 0.25 - 0
      std::sin(0.25),
  };
  for (int f = 0; f < 8; ++f) {
    EXPECT_NEAR(features(f, 0), expected[f], 1e-12) << "feature " << f;
  }
}

TEST(EncodingTest, WholeVehicleRelativeFeaturesByHand) {
  const MatrixXd features = EncodeHandScene(EmulatorForm::kWholeVehicle);
  ASSERT_EQ(features.rows(), 8);
  ASSERT_EQ(features.cols(), 1);
  // World offset (3, -1.5); heading pi/2: forward = +y, left = -x.
  const double du = -1.5, dv = -3.0;
  const double rel = std::hypot(6.0, 4.5);
  const double expected[8] = {Scaled(1.0, 0, 6),
                              Scaled(2.0, 0, 4.5),
                              0.0,
                              1.0,
                              Scaled(du, -rel, rel),
                              Scaled(dv, -rel, rel),
                              std::cos(0.25 - kPi / 2),
                              std::sin(0.25 - kPi / 2)};
  for (int f = 0; f < 8; ++f) {
    EXPECT_NEAR(features(f, 0), expected[f], 1e-12) << "feature " << f;
  }
}

TEST(EncodingTest, StraightFlag) {
  const EmulatorSpec spec = Spec("dyn1");
  EmulatorEncoding e;
  e.straight_flag = true;
  auto encoder = FeatureEncoder::Create(spec, e);
  ASSERT_TRUE(encoder.ok()) << encoder.status();
  MatrixXd controls(3, 3);
  controls << 1, 1, 1,  //
      -1, 1, 1,         //
      0.0, 0.5 * kStraightAngleThreshold, 0.3;
  MatrixXd features;
  encoder->Encode(controls, &features);
  EXPECT_EQ(features(3, 0), 1.0);
  EXPECT_EQ(features(3, 1), 1.0);
  EXPECT_EQ(features(3, 2), -1.0);
  EXPECT_EQ(features.topRows(3), InputScaling(spec).ToScaled(controls));
}

// en3's front sensor 24 (body (0.5, -0.4), beam +u) of the vehicle at
// (1, 2, 0): world (1.5, 1.6), beam (1, 0). The other vehicle at
// (4, 1.6, 0) covers x in [2, 4.5], y in [1.1, 2.1]; its corners from the
// rear-right, counter-clockwise: (2, 1.1) and (4.5, 1.1) right of the beam,
// (4.5, 2.1) and (2, 2.1) left of it. The sensor, at body (-2.5, 0) of the
// other vehicle, is behind its rear side and inside the other three.
TEST(EncodingTest, FlagsByHand) {
  const EmulatorSpec spec = Spec("en3");
  auto encoder = FeatureEncoder::Create(spec, Flagged("en3"));
  ASSERT_TRUE(encoder.ok()) << encoder.status();
  MatrixXd scene(6, 1);
  scene << 1, 2, 0, 4, 1.6, 0;
  MatrixXd features;
  encoder->Encode(scene, &features);
  const VectorXd sensor24 = features.col(24);
  EXPECT_EQ(sensor24[8], -1.0);  // beam (1, 0) does not point into y < WT
  const double expected[8] = {-1, -1, 1, 1, -1, 1, 1, 1};
  for (int f = 0; f < 8; ++f) {
    EXPECT_EQ(sensor24[9 + f], expected[f]) << "obstacle flag " << f;
  }
  // Right sensors point along -y, into the wall.
  EXPECT_EQ(features(8, 0), 1.0);
  EXPECT_EQ(features(8, 12), -1.0);  // left sensors: +y
  // Flags have no derivative; the other features keep theirs.
  std::vector<MatrixXd> jacobians;
  encoder->EncodeJacobian(scene.col(0), &jacobians);
  ASSERT_EQ(jacobians.size(), 34u);
  EXPECT_TRUE(jacobians[24].bottomRows(9).isZero());
  EXPECT_FALSE(jacobians[24].topRows(8).isZero());
}

// The flags expose exactly the jumps of docs/model.md §4, checked against the
// sensor model on random en4 scenes (both walls, one other vehicle):
// - a sensor inside a wall reads below 0 iff it points into a wall it is in
//   (rule 1), so its reading flips sign with that wall's flag;
// - a sensor strictly inside the other vehicle (all four side flags set)
//   reads below 0 with the vehicle alone (rule 2), and only then;
// - a beam with every corner of the other vehicle on one side of its line
//   never meets it: with the vehicle alone it reads R.
TEST(EncodingTest, FlagsMarkTheReadingRulesJumps) {
  const EmulatorSpec spec = Spec("en4");
  auto encoder = FeatureEncoder::Create(spec, Flagged("en4"));
  ASSERT_TRUE(encoder.ok()) << encoder.status();
  auto walls_only = SensorModel::Create(spec.vehicle, spec.environment);
  auto vehicle_only =
      SensorModel::Create(spec.vehicle, Environment{"none", {}});
  ASSERT_TRUE(walls_only.ok() && vehicle_only.ok());
  const std::vector<Sensor> sensors = SensorLayout(spec.vehicle);
  const double range = spec.vehicle.sensor_range;
  Rng rng(11);
  int in_wall = 0, in_vehicle = 0, corners_one_side = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    MatrixXd scene(6, 1);
    scene << Uniform(rng, spec.x.lo, spec.x.hi),
        Uniform(rng, spec.y.lo, spec.y.hi), Uniform(rng, -kPi, kPi),
        Uniform(rng, spec.obstacle_x.lo, spec.obstacle_x.hi),
        Uniform(rng, spec.obstacle_y.lo, spec.obstacle_y.hi),
        Uniform(rng, -kPi, kPi);
    const Pose main{scene(0), scene(1), scene(2)};
    const Pose other{scene(3), scene(4), scene(5)};
    MatrixXd f;
    encoder->Encode(scene, &f);
    for (size_t c = 0; c < sensors.size(); ++c) {
      const Vec2 p = BodyToWorld(main, sensors[c].position);
      const Vec2 u = BodyDirectionToWorld(main, sensors[c].direction);
      const double wall_reading = walls_only->ReadBeam(p, u, {});
      bool inside_a_wall = false, rule1 = false;
      for (int i = 0; i < 2; ++i) {
        const Wall& w = spec.environment.walls[i];
        const bool inside = Dot(w.normal, p) < w.offset;
        inside_a_wall |= inside;
        rule1 |= inside && f(8 + i, c) == 1.0;
      }
      if (inside_a_wall) {
        ++in_wall;
        EXPECT_EQ(wall_reading < 0.0, rule1);
      }
      const Pose obstacles[1] = {other};
      const double vehicle_reading = vehicle_only->ReadBeam(p, u, obstacles);
      const auto flags = f.col(c).segment(10, 8);
      const bool inside_vehicle = (flags.tail(4).array() == 1.0).all();
      in_vehicle += inside_vehicle;
      EXPECT_EQ(vehicle_reading < 0.0, inside_vehicle);
      const bool one_side = (flags.head(4).array() == flags[0]).all();
      if (one_side) {
        ++corners_one_side;
        EXPECT_EQ(vehicle_reading, range);
      }
    }
  }
  // Every case was met often enough to mean something.
  EXPECT_GT(in_wall, 1000);
  EXPECT_GT(in_vehicle, 100);
  EXPECT_GT(corners_one_side, 10000);
}

TEST(EncodingTest, RejectsEncodingsThatDoNotApply) {
  EmulatorEncoding flag;
  flag.straight_flag = true;
  absl::Status s = ValidateEncoding(Spec("en1"), flag);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("encoding.straight_flag"));
  s = ValidateEncoding(Spec("dyn1"),
                       Encoding(EmulatorForm::kPerSensor, false, false));
  EXPECT_THAT(s.message(), HasSubstr("encoding.form"));
  s = ValidateEncoding(Spec("dyn1"),
                       Encoding(EmulatorForm::kWholeVehicle, true, false));
  EXPECT_THAT(s.message(), HasSubstr("encoding.heading_cos_sin"));
  s = ValidateEncoding(Spec("dyn1"),
                       Encoding(EmulatorForm::kWholeVehicle, false, true));
  EXPECT_THAT(s.message(), HasSubstr("encoding.relative_obstacles"));
  EmulatorEncoding bad;
  bad.form = static_cast<EmulatorForm>(7);
  s = ValidateEncoding(Spec("en1"), bad);
  EXPECT_THAT(s.message(), HasSubstr("encoding.form: unknown value 7"));
  EXPECT_FALSE(FeatureEncoder::Create(Spec("en1"), flag).ok());
  EmulatorEncoding walls = Encoding(EmulatorForm::kWholeVehicle, true, false);
  walls.wall_flags = true;
  s = ValidateEncoding(Spec("en1"), walls);
  EXPECT_THAT(s.message(),
              HasSubstr("encoding.wall_flags: needs form per_sensor"));
  EmulatorEncoding obstacles = Flagged("en1");
  obstacles.obstacle_flags = true;
  s = ValidateEncoding(Spec("en1"), obstacles);
  EXPECT_THAT(s.message(),
              HasSubstr("encoding.obstacle_flags: the spec has no"));
  EmulatorEncoding only_walls;
  only_walls.wall_flags = true;
  s = ValidateEncoding(Spec("dyn1"), only_walls);
  EXPECT_THAT(s.message(), HasSubstr("encoding.wall_flags: only for sensors"));
  // The split form needs obstructing vehicles, and a sensors emulator.
  const EmulatorEncoding split =
      Encoding(EmulatorForm::kPerSensorSplit, true, true);
  EXPECT_TRUE(ValidateEncoding(Spec("en3"), split).ok());
  s = ValidateEncoding(Spec("en1"), split);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(),
            "encoding.form: per_sensor_split needs obstructing vehicles, the "
            "spec has none");
  s = ValidateEncoding(Spec("dyn1"),
                       Encoding(EmulatorForm::kPerSensorSplit, false, false));
  EXPECT_EQ(s.message(),
            "encoding.form: per_sensor_split is only for sensors emulators");
  EmulatorEncoding split_flags = Flagged("en3");
  split_flags.form = EmulatorForm::kPerSensorSplit;
  EXPECT_TRUE(ValidateEncoding(Spec("en3"), split_flags).ok());
}

}  // namespace
}  // namespace roboemu

#include "core/encoding.h"

#include <cmath>
#include <vector>

#include "core/dynamics.h"
#include "core/geometry.h"
#include "core/random.h"
#include "core/scaling.h"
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

// Sensor 0 (right face, rearmost) of en3's vehicle at (1, 2, pi/2), the
// other vehicle at (4, 0.5, 0.25), worked by hand.
TEST(EncodingTest, PerSensorRelativeFeaturesByHand) {
  const EmulatorSpec spec = Spec("en3");
  auto encoder = FeatureEncoder::Create(
      spec, Encoding(EmulatorForm::kPerSensor, true, true));
  ASSERT_TRUE(encoder.ok()) << encoder.status();
  VectorXd scene(6);
  scene << 1.0, 2.0, kPi / 2, 4.0, 0.5, 0.25;
  MatrixXd features;
  encoder->Encode(scene, &features);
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
  const EmulatorSpec spec = Spec("en3");
  auto encoder = FeatureEncoder::Create(
      spec, Encoding(EmulatorForm::kWholeVehicle, true, true));
  ASSERT_TRUE(encoder.ok()) << encoder.status();
  VectorXd scene(6);
  scene << 1.0, 2.0, kPi / 2, 4.0, 0.5, 0.25;
  MatrixXd features;
  encoder->Encode(scene, &features);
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
}

}  // namespace
}  // namespace roboemu

#include "core/emulator/trained_emulator.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/emulator/encoding.h"
#include "core/nn/network.h"
#include "core/base/random.h"

namespace roboemu {
namespace {

using ::testing::HasSubstr;

// A sensors emulator with a single right sensor: 3 inputs, 1 output.
// x in [0, 6], y in [0, 4], theta in [-pi, pi]; the reading in [-3, 3].
EmulatorSpec TinySpec() {
  EmulatorSpec s = *StandardEmulatorSpec("en1");
  s.name = "tiny \"one\"";
  s.vehicle.left_sensors = s.vehicle.front_sensors = s.vehicle.rear_sensors = 0;
  s.vehicle.right_sensors = 1;
  s.y = {0, 4};
  return s;
}

// 3-2-1: W1 = [[0.5, -0.25, 1.0], [0.1, 0.2, -0.3]], b1 = [0.05, -0.1],
// W2 = [[0.7, -1.2]], b2 = [0.3], column-major blocks.
NetworkWeights TinyNetwork() {
  NetworkWeights n;
  n.num_inputs = 3;
  n.hidden_units = 2;
  n.num_outputs = 1;
  n.weights.resize(11);
  n.weights << 0.5, 0.1, -0.25, 0.2, 1.0, -0.3, 0.05, -0.1, 0.7, -1.2, 0.3;
  return n;
}

TEST(TrainedEmulatorTest, QueryMatchesHandComputedNetwork) {
  auto e = TrainedEmulator::Create(TinySpec(), TinyNetwork());
  ASSERT_TRUE(e.ok()) << e.status();
  MatrixXd in(2, 3);
  // Scaled (0.5, 0.5, 0.5) and (-1, 0, 0).
  in << 4.5, 3.0, kPi / 2,  //
      0.0, 2.0, 0.0;
  MatrixXd out;
  ASSERT_TRUE((*e)->Query(in, &out, nullptr).ok());
  ASSERT_EQ(out.rows(), 2);
  ASSERT_EQ(out.cols(), 1);
  const double h0 = std::tanh(0.25 - 0.125 + 0.5 + 0.05);
  const double h1 = std::tanh(0.05 + 0.1 - 0.15 - 0.1);
  EXPECT_NEAR(out(0, 0), 3.0 * (0.7 * h0 - 1.2 * h1 + 0.3), 1e-14);
  const double g0 = std::tanh(-0.5 + 0.05), g1 = std::tanh(-0.1 - 0.1);
  EXPECT_NEAR(out(1, 0), 3.0 * (0.7 * g0 - 1.2 * g1 + 0.3), 1e-14);
}

TEST(TrainedEmulatorTest, QueryWrapsHeadings) {
  auto e = TrainedEmulator::Create(TinySpec(), TinyNetwork());
  ASSERT_TRUE(e.ok()) << e.status();
  MatrixXd in(3, 3);
  in << 4.5, 3.0, kPi / 2,  //
      4.5, 3.0, kPi / 2 + 2 * kPi, //
      4.5, 3.0, kPi / 2 - 4 * kPi;
  MatrixXd out;
  ASSERT_TRUE((*e)->Query(in, &out, nullptr).ok());
  EXPECT_NEAR(out(1, 0), out(0, 0), 1e-12);
  EXPECT_NEAR(out(2, 0), out(0, 0), 1e-12);
}

TEST(TrainedEmulatorTest, JacobianMatchesFiniteDifferences) {
  // A random 6-7-34 network on en3.
  const EmulatorSpec spec = *StandardEmulatorSpec("en3");
  NetworkWeights n;
  n.num_inputs = 6;
  n.hidden_units = 7;
  n.num_outputs = 34;
  n.weights.resize(7 * 6 + 7 + 34 * 7 + 34);
  Rng rng(3);
  for (Eigen::Index i = 0; i < n.weights.size(); ++i) {
    n.weights[i] = Uniform(rng, -1, 1);
  }
  auto e = *TrainedEmulator::Create(spec, n);
  MatrixXd in(4, 6);
  for (int r = 0; r < 4; ++r) {
    in.row(r) << Uniform(rng, 0, 6), Uniform(rng, 0, 4.5),
        Uniform(rng, -3, 3), Uniform(rng, 0, 6), Uniform(rng, 0, 4.5),
        Uniform(rng, -3, 3);
  }
  MatrixXd out;
  std::vector<MatrixXd> jac;
  ASSERT_TRUE(e->Query(in, &out, &jac).ok());
  ASSERT_EQ(jac.size(), 4u);
  const double h = 1e-5;
  for (int r = 0; r < 4; ++r) {
    ASSERT_EQ(jac[r].rows(), 34);
    ASSERT_EQ(jac[r].cols(), 6);
    for (int c = 0; c < 6; ++c) {
      MatrixXd plus = in.row(r), minus = in.row(r);
      plus(0, c) += h;
      minus(0, c) -= h;
      MatrixXd op, om;
      ASSERT_TRUE(e->Query(plus, &op, nullptr).ok());
      ASSERT_TRUE(e->Query(minus, &om, nullptr).ok());
      const VectorXd fd = ((op - om) / (2 * h)).transpose();
      for (int o = 0; o < 34; ++o) {
        EXPECT_NEAR(jac[r](o, c), fd[o], 1e-6 * (1 + std::abs(fd[o])))
            << r << " " << o << " " << c;
      }
    }
  }
}

TEST(TrainedEmulatorTest, QueryRejectsBadInput) {
  auto e = *TrainedEmulator::Create(TinySpec(), TinyNetwork());
  MatrixXd out;
  MatrixXd wide(1, 4);
  wide.setZero();
  EXPECT_EQ(e->Query(wide, &out, nullptr).code(),
            absl::StatusCode::kInvalidArgument);
  MatrixXd nan(2, 3);
  nan.setZero();
  nan(1, 2) = std::nan("");
  const absl::Status s = e->Query(nan, &out, nullptr);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("row 1 column 2"));
}

TEST(TrainedEmulatorTest, CreateRejectsShapeMismatch) {
  NetworkWeights n = TinyNetwork();
  EXPECT_FALSE(
      TrainedEmulator::Create(*StandardEmulatorSpec("en1"), n).ok());  // 34 out
  n.weights.resize(5);
  EXPECT_FALSE(TrainedEmulator::Create(TinySpec(), n).ok());
}

TEST(TrainedEmulatorTest, SerializeParseRoundTripIsExact) {
  // dyn1 with ackermann steering and awkward values.
  EmulatorSpec spec = *StandardEmulatorSpec("dyn1");
  spec.dynamics.steering = SteeringModel::kAckermann;
  spec.dynamics.wheelbase = 1.0 / 3.0;
  spec.dynamics.max_steer = 0.1;
  NetworkWeights n;
  n.num_inputs = 3;
  n.hidden_units = 5;
  n.num_outputs = 3;
  n.weights.resize(5 * 3 + 5 + 3 * 5 + 3);
  Rng rng(9);
  for (Eigen::Index i = 0; i < n.weights.size(); ++i) {
    n.weights[i] = StandardNormal(rng) * 1e-3 / 7.0;
  }
  auto e = *TrainedEmulator::Create(spec, n);
  const std::string text = e->Serialize();
  EXPECT_EQ(text.rfind("roboemu-emulator 1\n", 0), 0u);
  auto back = TrainedEmulator::Parse(text);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ((*back)->Serialize(), text);
  EXPECT_EQ((*back)->network().weights, n.weights);
  EXPECT_EQ((*back)->spec().dynamics.wheelbase, 1.0 / 3.0);
  EXPECT_EQ((*back)->spec().dynamics.steering, SteeringModel::kAckermann);
  MatrixXd in(3, 3);
  in << 1, -1, 0.05,  //
      0, 1, 0.0,      //
      1, 1, 0.1;
  MatrixXd a, b;
  ASSERT_TRUE(e->Query(in, &a, nullptr).ok());
  ASSERT_TRUE((*back)->Query(in, &b, nullptr).ok());
  EXPECT_EQ(a, b);

  // A sensors emulator: walls, name with quotes.
  auto t = *TrainedEmulator::Create(TinySpec(), TinyNetwork());
  auto t2 = TrainedEmulator::Parse(t->Serialize());
  ASSERT_TRUE(t2.ok()) << t2.status();
  EXPECT_EQ((*t2)->spec().name, "tiny \"one\"");
  EXPECT_EQ((*t2)->spec().environment.walls.size(), 1u);
  EXPECT_EQ((*t2)->Serialize(), t->Serialize());
}

TEST(TrainedEmulatorTest, ParseRejectsCorruptText) {
  auto e = *TrainedEmulator::Create(TinySpec(), TinyNetwork());
  const std::string text = e->Serialize();
  EXPECT_EQ(TrainedEmulator::Parse("").status().code(),
            absl::StatusCode::kDataLoss);
  EXPECT_EQ(TrainedEmulator::Parse(text.substr(0, text.size() / 2))
                .status()
                .code(),
            absl::StatusCode::kDataLoss);
  // One changed digit in a weight.
  std::string flipped = text;
  const size_t pos = flipped.find("weights ");
  ASSERT_NE(pos, std::string::npos);
  const size_t digit = flipped.find_first_of("123456789", pos + 12);
  flipped[digit] = flipped[digit] == '1' ? '2' : '1';
  EXPECT_EQ(TrainedEmulator::Parse(flipped).status().code(),
            absl::StatusCode::kDataLoss);
  // Garbage.
  EXPECT_FALSE(TrainedEmulator::Parse("hello\nchecksum 0000000000000000\n").ok());
}

// TinySpec() and TinyNetwork() as written by the build before version 2
// (git 359106b).
constexpr char kStoredVersion1Text[] = R"(roboemu-emulator 1
name tiny \"one\"
kind sensors
vehicle.width 0x1p+0
vehicle.dist_axle_rear 0x1p+1
vehicle.dist_axle_front 0x1p-1
vehicle.sensor_range 0x1.8p+1
vehicle.right_sensors 1
vehicle.left_sensors 0
vehicle.front_sensors 0
vehicle.rear_sensors 0
environment.name straight
environment.walls 1
wall 0x0p+0 0x1p+0 0x1p-1
wall_thickness 0x1p-1
num_obstacles 0
x 0x0p+0 0x1.8p+2
y 0x0p+0 0x1p+2
theta -0x1.921fb54442d18p+1 0x1.921fb54442d18p+1
obstacle_x 0x0p+0 0x0p+0
obstacle_y 0x0p+0 0x0p+0
obstacle_theta 0x0p+0 0x0p+0
dynamics.dist_per_interval 0x1p-2
dynamics.steering seed
dynamics.steer_scale 0x1.3333333333333p+0
dynamics.wheelbase 0x1.8p+0
dynamics.max_steer 0x1.3333333333333p-1
dynamics.vehicle_width 0x1p+0
zero_angle_probability 0x1.999999999999ap-4
network.num_inputs 3
network.hidden_units 2
network.num_outputs 1
weights 11
0x1p-1
0x1.999999999999ap-4
-0x1p-2
0x1.999999999999ap-3
0x1p+0
-0x1.3333333333333p-2
0x1.999999999999ap-5
-0x1.999999999999ap-4
0x1.6666666666666p-1
-0x1.3333333333333p+0
0x1.3333333333333p-2
checksum 2f9a97974339c8b5
)";

TEST(TrainedEmulatorTest, ParsesStoredVersion1Text) {
  auto e = TrainedEmulator::Parse(kStoredVersion1Text);
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_TRUE(IsSeedEncoding((*e)->encoding()));
  EXPECT_EQ((*e)->network().hidden_layers, 1);
  EXPECT_EQ((*e)->network().weights, TinyNetwork().weights);
  EXPECT_EQ((*e)->spec().name, "tiny \"one\"");
  // The seed's encoding still writes version 1, byte for byte.
  EXPECT_EQ((*e)->Serialize(), kStoredVersion1Text);
}

NetworkWeights RandomNetwork(int inputs, int hidden, int outputs, int layers,
                             uint64_t seed) {
  NetworkWeights n;
  n.num_inputs = inputs;
  n.hidden_units = hidden;
  n.num_outputs = outputs;
  n.hidden_layers = layers;
  n.weights.resize(NumNetworkParameters(inputs, hidden, outputs, layers));
  Rng rng(seed);
  for (Eigen::Index i = 0; i < n.weights.size(); ++i) {
    n.weights[i] = Uniform(rng, -1, 1);
  }
  return n;
}

// An emulator of `spec_name` with `encoding` and a random network that fits.
std::shared_ptr<const TrainedEmulator> RandomEmulator(
    const char* spec_name, const EmulatorEncoding& encoding, int layers = 1) {
  const EmulatorSpec spec = *StandardEmulatorSpec(spec_name);
  const FeatureEncoder encoder = *FeatureEncoder::Create(spec, encoding);
  auto e = TrainedEmulator::Create(
      spec, encoding,
      RandomNetwork(encoder.num_features(), 7, encoder.num_network_outputs(),
                    layers, 17));
  EXPECT_TRUE(e.ok()) << e.status();
  return *e;
}

EmulatorEncoding MakeEncoding(EmulatorForm form, bool cos_sin, bool relative,
                              bool flag = false) {
  EmulatorEncoding e;
  e.form = form;
  e.heading_cos_sin = cos_sin;
  e.relative_obstacles = relative;
  e.straight_flag = flag;
  return e;
}

// d physical output / d physical input against central differences, for
// every form and encoding. Headings stay clear of the wrap at +/-pi (for
// the beams too: their offsets are multiples of pi/2).
TEST(TrainedEmulatorTest, EncodedJacobiansMatchFiniteDifferences) {
  struct Case {
    const char* spec;
    EmulatorEncoding encoding;
    int layers;
  };
  std::vector<Case> cases;
  for (EmulatorForm form :
       {EmulatorForm::kWholeVehicle, EmulatorForm::kPerSensor}) {
    for (bool cos_sin : {false, true}) {
      for (bool relative : {false, true}) {
        cases.push_back({"en3", MakeEncoding(form, cos_sin, relative), 1});
      }
    }
    cases.push_back({"en2", MakeEncoding(form, true, false), 2});
  }
  EmulatorEncoding flagged =
      MakeEncoding(EmulatorForm::kPerSensor, true, true);
  flagged.wall_flags = true;
  flagged.obstacle_flags = true;
  cases.push_back({"en3", flagged, 2});
  flagged.relative_obstacles = false;
  cases.push_back({"en4", flagged, 1});
  cases.push_back({"dyn1", MakeEncoding(EmulatorForm::kWholeVehicle, false,
                                        false, true), 1});
  for (const Case& c : cases) {
    SCOPED_TRACE(absl::StrCat(c.spec, ", ", DescribeEncoding(c.encoding),
                              ", layers ", c.layers));
    auto e = RandomEmulator(c.spec, c.encoding, c.layers);
    ASSERT_NE(e, nullptr);
    MatrixXd in;
    if (e->spec().kind == EmulatorKind::kDynamics) {
      in.resize(2, 3);
      in << 1, -1, 0.2,  //
          1, 1, 0.45;
    } else if (e->num_inputs() == 6) {
      in.resize(3, 6);
      in << 1.3, 2.1, 0.7, 4.2, 1.4, -2.2,  //
          4.6, 0.8, -2.2, 0.9, 3.3, 1.1,    //
          2.5, 3.7, 2.0, 5.1, 0.4, -0.9;
    } else {
      in.resize(2, 3);
      in << 1.3, 2.1, 0.7,  //
          2.5, 3.7, -2.2;
    }
    MatrixXd out;
    std::vector<MatrixXd> jac;
    ASSERT_TRUE(e->Query(in, &out, &jac).ok());
    ASSERT_EQ(out.cols(), NumOutputs(e->spec()));
    const double h = 1e-6;
    for (Eigen::Index r = 0; r < in.rows(); ++r) {
      ASSERT_EQ(jac[r].rows(), out.cols());
      ASSERT_EQ(jac[r].cols(), in.cols());
      for (Eigen::Index i = 0; i < in.cols(); ++i) {
        MatrixXd plus = in.row(r), minus = in.row(r);
        plus(0, i) += h;
        minus(0, i) -= h;
        MatrixXd op, om;
        ASSERT_TRUE(e->Query(plus, &op, nullptr).ok());
        ASSERT_TRUE(e->Query(minus, &om, nullptr).ok());
        const VectorXd fd = ((op - om) / (2 * h)).transpose();
        for (Eigen::Index o = 0; o < fd.size(); ++o) {
          ASSERT_NEAR(jac[r](o, i), fd[o], 1e-5 * (1 + std::abs(fd[o])))
              << "row " << r << " output " << o << " input " << i;
        }
      }
    }
  }
}

// One pose of a per-sensor en1 emulator with cos/sin beams: the network
// evaluated by hand on hand-computed features of two sensors.
TEST(TrainedEmulatorTest, PerSensorQueryMatchesNetworkOnHandFeatures) {
  const EmulatorEncoding encoding =
      MakeEncoding(EmulatorForm::kPerSensor, true, false);
  // 4-3-1.
  const NetworkWeights net = RandomNetwork(4, 3, 1, 1, 23);
  auto e = TrainedEmulator::Create(*StandardEmulatorSpec("en1"), encoding, net);
  ASSERT_TRUE(e.ok()) << e.status();
  MatrixXd in(1, 3);
  in << 1.0, 2.0, kPi / 2;
  MatrixXd out;
  ASSERT_TRUE((*e)->Query(in, &out, nullptr).ok());
  ASSERT_EQ(out.cols(), 34);
  // Heading pi/2 maps body (u, v) to world offset (-v, u) and turns beams
  // likewise. Positions scale from [lo - reach, hi + reach] with reach =
  // |(-2, 0.4)|, the rear corner sensors'.
  const double reach = std::hypot(2.0, 0.4);
  auto scaled = [](double v, double lo, double hi) {
    return (v - 0.5 * (lo + hi)) / (0.5 * (hi - lo));
  };
  auto network = [&net](const double f[4]) {
    const auto& w = net.weights;
    double y = w[3 * 4 + 3 + 3];  // b2
    for (int j = 0; j < 3; ++j) {
      double a = w[12 + j];  // b1
      for (int i = 0; i < 4; ++i) a += w[i * 3 + j] * f[i];
      y += w[15 + j] * std::tanh(a);
    }
    return 3.0 * y;  // readings scale from [-3, 3]
  };
  // Sensor 0: body (-2 + sep/2, -0.5), beam (0, -1) -> world (1.5,
  // 2 - 2 + sep/2), beam (1, 0).
  const double sep = 2.5 / 12;
  const double f0[4] = {scaled(1.5, -reach, 6 + reach),
                        scaled(sep / 2, -reach, 4.5 + reach), 1.0, 0.0};
  EXPECT_NEAR(out(0, 0), network(f0), 1e-12);
  // Sensor 24 (front, from the right): body (0.5, -0.4), beam (1, 0) ->
  // world (1.4, 2.5), beam (0, 1).
  const double f24[4] = {scaled(1.4, -reach, 6 + reach),
                         scaled(2.5, -reach, 4.5 + reach), 0.0, 1.0};
  EXPECT_NEAR(out(0, 24), network(f24), 1e-12);
}

TEST(TrainedEmulatorTest, Version2RoundTripKeepsEncodingAndDepth) {
  auto e = RandomEmulator(
      "en4", MakeEncoding(EmulatorForm::kPerSensor, true, true), 2);
  ASSERT_NE(e, nullptr);
  const std::string text = e->Serialize();
  EXPECT_EQ(text.rfind("roboemu-emulator 2\n", 0), 0u);
  EXPECT_THAT(text, HasSubstr("\nencoding.form per_sensor\n"));
  EXPECT_THAT(text, HasSubstr("\nnetwork.hidden_layers 2\n"));
  auto back = TrainedEmulator::Parse(text);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ((*back)->encoding(), e->encoding());
  EXPECT_EQ((*back)->network().hidden_layers, 2);
  EXPECT_EQ((*back)->network().weights, e->network().weights);
  EXPECT_EQ((*back)->Serialize(), text);
  MatrixXd in(1, 6);
  in << 1.0, 2.0, 0.3, 3.0, 1.0, -1.0;
  MatrixXd a, b;
  ASSERT_TRUE(e->Query(in, &a, nullptr).ok());
  ASSERT_TRUE((*back)->Query(in, &b, nullptr).ok());
  EXPECT_EQ(a, b);
  // A flag that does not fit the emulator is a well-formed but invalid text.
  std::string body = text.substr(0, text.rfind("checksum "));
  const std::string from = "encoding.straight_flag 0\n";
  body.replace(body.find(from), from.size(), "encoding.straight_flag 1\n");
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : body) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  const absl::Status s =
      TrainedEmulator::Parse(absl::StrFormat("%schecksum %016x\n", body, h))
          .status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_THAT(std::string(s.message()), HasSubstr("encoding.straight_flag"));
}

// Flags need version 3; the text keeps them and gives back the same bits.
TEST(TrainedEmulatorTest, Version3RoundTripKeepsFlags) {
  EmulatorEncoding flagged = MakeEncoding(EmulatorForm::kPerSensor, true, true);
  flagged.wall_flags = true;
  flagged.obstacle_flags = true;
  auto e = RandomEmulator("en4", flagged, 2);
  ASSERT_NE(e, nullptr);
  const std::string text = e->Serialize();
  EXPECT_EQ(text.rfind("roboemu-emulator 3\n", 0), 0u);
  EXPECT_THAT(text, HasSubstr("\nencoding.straight_flag 0\n"
                              "encoding.wall_flags 1\n"
                              "encoding.obstacle_flags 1\n"));
  auto back = TrainedEmulator::Parse(text);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ((*back)->encoding(), flagged);
  EXPECT_EQ((*back)->Serialize(), text);
  MatrixXd in(2, 6);
  in << 1.0, 2.0, 0.3, 3.0, 1.0, -1.0,  //
      0.4, 0.2, -2.9, 1.0, 0.1, 2.0;
  MatrixXd a, b;
  ASSERT_TRUE(e->Query(in, &a, nullptr).ok());
  ASSERT_TRUE((*back)->Query(in, &b, nullptr).ok());
  EXPECT_EQ(a, b);
  // Without flags the text stays version 2.
  flagged.wall_flags = flagged.obstacle_flags = false;
  EXPECT_EQ(RandomEmulator("en4", flagged, 2)->Serialize().rfind(
                "roboemu-emulator 2\n", 0),
            0u);
}

TEST(TrainedEmulatorTest, CreateRejectsNetworkThatDoesNotFitTheEncoding) {
  const EmulatorSpec spec = *StandardEmulatorSpec("en1");
  const EmulatorEncoding per_sensor =
      MakeEncoding(EmulatorForm::kPerSensor, true, false);
  // 4 features, 1 output: a 3-7-34 network does not fit.
  const absl::Status s =
      TrainedEmulator::Create(spec, per_sensor, RandomNetwork(3, 7, 34, 1, 1))
          .status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("4 network inputs, 1"));
  EXPECT_TRUE(
      TrainedEmulator::Create(spec, per_sensor, RandomNetwork(4, 7, 1, 1, 1))
          .ok());
}

// True if a and b have the same shape and the same bits.
bool SameBits(const MatrixXd& a, const MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// `rows` random physical query rows inside the emulator's ranges.
MatrixXd RandomQueries(const TrainedEmulator& e, int rows, Rng& rng) {
  const VectorXd per = e.input_scaling().PhysicalPerScaled();
  const MatrixXd scaled = MatrixXd::NullaryExpr(
      e.num_inputs(), rows, [&rng] { return Uniform(rng, -1, 1); });
  return e.input_scaling().ToPhysical(scaled).transpose();
}

// A query row's outputs and Jacobian do not depend on the other rows of the
// call: for every encoding and depth and batches of every size, each row
// has the bits of the same row queried alone and queried behind two others.
TEST(TrainedEmulatorTest, EachRowIsIndependentOfTheBatch) {
  struct Case {
    const char* spec;
    EmulatorEncoding encoding;
    int layers;
  };
  EmulatorEncoding flagged = MakeEncoding(EmulatorForm::kPerSensor, true, true);
  flagged.wall_flags = true;
  flagged.obstacle_flags = true;
  const Case cases[] = {
      {"en1", EmulatorEncoding{}, 1},
      {"en3", EmulatorEncoding{}, 2},
      {"dyn1", EmulatorEncoding{}, 1},
      {"en3", MakeEncoding(EmulatorForm::kWholeVehicle, true, true), 3},
      {"en1", MakeEncoding(EmulatorForm::kPerSensor, true, false), 1},
      {"en4", flagged, 2},
      {"dyn1", MakeEncoding(EmulatorForm::kWholeVehicle, false, false, true),
       4},
  };
  for (const Case& c : cases) {
    auto e = RandomEmulator(c.spec, c.encoding, c.layers);
    ASSERT_NE(e, nullptr);
    Rng rng(31);
    for (int size : {1, 2, 3, 4, 7, 9, 17, 64, 1000}) {
      SCOPED_TRACE(absl::StrCat(c.spec, ", ", DescribeEncoding(c.encoding),
                                ", layers ", c.layers, ", batch ", size));
      const MatrixXd in = RandomQueries(*e, size, rng);
      MatrixXd shifted(size + 2, in.cols());
      shifted << RandomQueries(*e, 2, rng), in;
      MatrixXd out, out_shifted, out_alone;
      std::vector<MatrixXd> jac, jac_shifted, jac_alone;
      ASSERT_TRUE(e->Query(in, &out, &jac).ok());
      ASSERT_TRUE(e->Query(shifted, &out_shifted, &jac_shifted).ok());
      int mismatches = 0;
      for (int r = 0; r < size; ++r) {
        ASSERT_TRUE(e->Query(in.row(r), &out_alone, &jac_alone).ok());
        mismatches += !SameBits(out.row(r), out_alone);
        mismatches += !SameBits(out.row(r), out_shifted.row(r + 2));
        mismatches += !SameBits(jac[r], jac_alone[0]);
        mismatches += !SameBits(jac[r], jac_shifted[r + 2]);
      }
      EXPECT_EQ(mismatches, 0);
    }
  }
}

}  // namespace
}  // namespace roboemu

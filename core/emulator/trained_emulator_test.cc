#include "core/emulator/trained_emulator.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/base/random.h"
#include "core/emulator/encoding.h"
#include "core/emulator/test_emulators.h"
#include "core/nn/network.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

using test_emulators::MakeEncoding;
using test_emulators::RandomEmulator;
using test_emulators::RandomNetwork;
using test_emulators::TinyNetwork;
using test_emulators::TinySpec;
using ::testing::HasSubstr;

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
  in << 4.5, 3.0, kPi / 2,          //
      4.5, 3.0, kPi / 2 + 2 * kPi,  //
      4.5, 3.0, kPi / 2 - 4 * kPi;
  MatrixXd out;
  ASSERT_TRUE((*e)->Query(in, &out, nullptr).ok());
  EXPECT_NEAR(out(1, 0), out(0, 0), 1e-12);
  EXPECT_NEAR(out(2, 0), out(0, 0), 1e-12);
}

// Every Jacobian of `e` at the rows of `in` (`jac`, as Query gave them)
// against central differences of step h, within rel_tol * (1 + |fd|).
void ExpectFiniteDifferenceJacobians(const TrainedEmulator& e,
                                     const MatrixXd& in,
                                     const std::vector<MatrixXd>& jac, double h,
                                     double rel_tol) {
  ASSERT_EQ(jac.size(), static_cast<size_t>(in.rows()));
  for (Eigen::Index r = 0; r < in.rows(); ++r) {
    ASSERT_EQ(jac[r].cols(), in.cols());
    for (Eigen::Index i = 0; i < in.cols(); ++i) {
      MatrixXd plus = in.row(r), minus = in.row(r);
      plus(0, i) += h;
      minus(0, i) -= h;
      MatrixXd op, om;
      ASSERT_TRUE(e.Query(plus, &op, nullptr).ok());
      ASSERT_TRUE(e.Query(minus, &om, nullptr).ok());
      const VectorXd fd = ((op - om) / (2 * h)).transpose();
      ASSERT_EQ(jac[r].rows(), fd.size());
      for (Eigen::Index o = 0; o < fd.size(); ++o) {
        EXPECT_NEAR(jac[r](o, i), fd[o], rel_tol * (1 + std::abs(fd[o])))
            << "row " << r << " output " << o << " input " << i;
      }
    }
  }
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
    in.row(r) << Uniform(rng, 0, 6), Uniform(rng, 0, 4.5), Uniform(rng, -3, 3),
        Uniform(rng, 0, 6), Uniform(rng, 0, 4.5), Uniform(rng, -3, 3);
  }
  MatrixXd out;
  std::vector<MatrixXd> jac;
  ASSERT_TRUE(e->Query(in, &out, &jac).ok());
  ASSERT_EQ(jac.size(), 4u);
  for (const MatrixXd& j : jac) {
    ASSERT_EQ(j.rows(), 34);
    ASSERT_EQ(j.cols(), 6);
  }
  ExpectFiniteDifferenceJacobians(*e, in, jac, 1e-5, 1e-6);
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
  // One column per query: the same check and message.
  EXPECT_EQ(e->QueryColumns(nan.transpose(), &out, nullptr), s);
  EXPECT_EQ(e->QueryColumns(wide.transpose(), &out, nullptr).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(TrainedEmulatorTest, CreateRejectsShapeMismatch) {
  NetworkWeights n = TinyNetwork();
  EXPECT_FALSE(
      TrainedEmulator::Create(*StandardEmulatorSpec("en1"), n).ok());  // 34 out
  n.weights.resize(5);
  EXPECT_FALSE(TrainedEmulator::Create(TinySpec(), n).ok());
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
  EmulatorEncoding flagged = MakeEncoding(EmulatorForm::kPerSensor, true, true);
  flagged.wall_flags = true;
  flagged.obstacle_flags = true;
  cases.push_back({"en3", flagged, 2});
  flagged.relative_obstacles = false;
  cases.push_back({"en4", flagged, 1});
  EmulatorEncoding split =
      MakeEncoding(EmulatorForm::kPerSensorSplit, true, true);
  cases.push_back({"en3", split, 1});
  split.wall_flags = true;
  split.obstacle_flags = true;
  cases.push_back({"en4", split, 2});
  cases.push_back(
      {"dyn1", MakeEncoding(EmulatorForm::kWholeVehicle, false, false, true),
       1});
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
    ASSERT_NO_FATAL_FAILURE(
        ExpectFiniteDifferenceJacobians(*e, in, jac, 1e-6, 1e-5));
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

// The split form's reading is the combination of the network's two
// outputs on the per-sensor features, each scaled from [-R, R].
TEST(TrainedEmulatorTest, SplitQueryCombinesTheNetworksTwoReadings) {
  const EmulatorEncoding encoding =
      MakeEncoding(EmulatorForm::kPerSensorSplit, true, true);
  auto e = RandomEmulator("en3", encoding);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->network().num_outputs, 2);
  MatrixXd in(3, 6);
  in << 1.3, 2.1, 0.7, 4.2, 1.4, -2.2,  //
      4.6, 0.8, -2.2, 0.9, 3.3, 1.1,    //
      2.5, 3.7, 2.0, 5.1, 0.4, -0.9;
  MatrixXd out;
  ASSERT_TRUE(e->Query(in, &out, nullptr).ok());
  ASSERT_EQ(out.cols(), 34);
  auto encoder = FeatureEncoder::Create(e->spec(), encoding);
  ASSERT_TRUE(encoder.ok());
  MatrixXd features, parts;
  encoder->Encode(in.transpose(), &features);
  EvaluateNetwork(e->network(), features, &parts);
  int from_walls = 0, from_vehicles = 0;
  for (int r = 0; r < 3; ++r) {
    for (int s = 0; s < 34; ++s) {
      const double walls = parts(0, r * 34 + s);
      const double vehicles = parts(1, r * 34 + s);
      const double reading = walls < 0 ? walls : std::min(walls, vehicles);
      EXPECT_NEAR(out(r, s), 3.0 * reading, 1e-12) << r << " " << s;
      ++(reading == walls ? from_walls : from_vehicles);
    }
  }
  EXPECT_GT(from_walls, 0);
  EXPECT_GT(from_vehicles, 0);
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
      MatrixXd out_columns;
      std::vector<MatrixXd> jac_columns;
      ASSERT_TRUE(
          e->QueryColumns(in.transpose(), &out_columns, &jac_columns).ok());
      int mismatches = !SameBits(out_columns.transpose(), out);
      for (int r = 0; r < size; ++r) {
        ASSERT_TRUE(e->Query(in.row(r), &out_alone, &jac_alone).ok());
        mismatches += !SameBits(out.row(r), out_alone);
        mismatches += !SameBits(out.row(r), out_shifted.row(r + 2));
        mismatches += !SameBits(jac[r], jac_alone[0]);
        mismatches += !SameBits(jac[r], jac_shifted[r + 2]);
        mismatches += !SameBits(jac[r], jac_columns[r]);
      }
      EXPECT_EQ(mismatches, 0);
    }
  }
}

}  // namespace
}  // namespace roboemu

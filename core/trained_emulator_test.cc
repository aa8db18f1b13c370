#include "core/trained_emulator.h"

#include <cmath>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "core/random.h"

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

}  // namespace
}  // namespace roboemu

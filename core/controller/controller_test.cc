#include "core/controller/controller.h"

#include <cmath>

#include "core/base/random.h"
#include "core/controller/steering_policy.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

using ::testing::HasSubstr;

Controller Initial(uint64_t seed, int layers = 2) {
  ControllerOptions options;
  options.hidden_layers = layers;
  Rng rng(seed);
  // A large output range so that tanh(y) is far from linear.
  absl::StatusOr<Controller> c = Controller::CreateInitial(options, 1.0, rng);
  EXPECT_TRUE(c.ok()) << c.status();
  return *std::move(c);
}

MatrixXd RandomInputs(int n, Rng& rng) {
  MatrixXd inputs(36, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < 34; ++i) inputs(i, j) = Uniform(rng, -3.0, 3.0);
    const double a = Uniform(rng, -kPi, kPi);
    inputs(34, j) = std::cos(a);
    inputs(35, j) = std::sin(a);
  }
  return inputs;
}

// Sum of c_j * steer_j: its gradient is what Backward returns for d_steer =
// c.
double Weighted(const Controller& c, const MatrixXd& inputs,
                const VectorXd& weights) {
  VectorXd steer(inputs.cols());
  c.Steer(inputs, steer);
  return weights.dot(steer);
}

TEST(ControllerTest, ShapeAndScalingFollowTheInterface) {
  const Controller c = Initial(1);
  EXPECT_EQ(c.num_inputs(), 36);
  EXPECT_EQ(c.network().num_outputs, 1);
  EXPECT_EQ(c.num_parameters(), 32 * 37 + 32 * 33 + 33);
  // With every weight zero except the output bias b: steer = 0.6 tanh(b).
  NetworkWeights w = c.network();
  w.weights.setZero();
  w.weights(w.weights.size() - 1) = 0.5;
  absl::StatusOr<Controller> constant = Controller::Create(c.options(), w);
  ASSERT_TRUE(constant.ok());
  VectorXd steer(1);
  Rng rng(3);
  constant->Steer(RandomInputs(1, rng), steer);
  EXPECT_NEAR(steer(0), 0.6 * std::tanh(0.5), 1e-15);
  // One hidden layer, one unit reading r0 only with weight 1: the reading
  // enters as r0 / R. steer = 0.6 tanh(1 * tanh(r0 / 3)).
  ControllerOptions one;
  one.hidden_layers = 1;
  one.hidden_units = 1;
  NetworkWeights tiny{36, 1, 1, 1, VectorXd::Zero(36 + 1 + 2)};
  tiny.weights(0) = 1.0;   // W1(0, r0)
  tiny.weights(37) = 1.0;  // Wout
  absl::StatusOr<Controller> t = Controller::Create(one, tiny);
  ASSERT_TRUE(t.ok()) << t.status();
  MatrixXd in = MatrixXd::Zero(36, 1);
  in(0, 0) = 1.5;
  t->Steer(in, steer);
  EXPECT_NEAR(steer(0), 0.6 * std::tanh(std::tanh(0.5)), 1e-15);
}

TEST(ControllerTest, ForwardMatchesTheStoredModelsEvaluation) {
  for (int layers : {1, 2, 3}) {
    const Controller c = Initial(2, layers);
    Rng rng(4);
    const MatrixXd inputs = RandomInputs(20, rng);
    VectorXd a(20), b(20);
    c.Steer(inputs, a);
    Controller::Tape tape;
    c.Forward(inputs, &tape, b);
    for (int j = 0; j < 20; ++j) {
      EXPECT_NEAR(a(j), b(j), 1e-14);
      EXPECT_LE(std::abs(a(j)), 0.6);
    }
  }
}

TEST(ControllerTest, BackwardMatchesFiniteDifferences) {
  for (int layers : {1, 2}) {
    const Controller c = Initial(5, layers);
    Rng rng(6);
    const MatrixXd inputs = RandomInputs(7, rng);
    VectorXd d_steer(7);
    for (int j = 0; j < 7; ++j) d_steer(j) = Uniform(rng, -1.0, 1.0);
    Controller::Tape tape;
    VectorXd steer(7);
    c.Forward(inputs, &tape, steer);
    VectorXd grad = VectorXd::Zero(c.num_parameters());
    MatrixXd d_inputs;
    c.Backward(tape, d_steer, grad, &d_inputs);
    const double h = 1e-6;
    for (int i = 0; i < c.num_parameters(); i += 7) {
      NetworkWeights plus = c.network(), minus = c.network();
      plus.weights(i) += h;
      minus.weights(i) -= h;
      const double fd =
          (Weighted(*Controller::Create(c.options(), plus), inputs, d_steer) -
           Weighted(*Controller::Create(c.options(), minus), inputs, d_steer)) /
          (2 * h);
      EXPECT_NEAR(grad(i), fd, 1e-7 * (1.0 + std::abs(fd))) << "weight " << i;
    }
    ASSERT_EQ(d_inputs.rows(), 36);
    ASSERT_EQ(d_inputs.cols(), 7);
    for (int j = 0; j < 7; ++j) {
      for (int i = 0; i < 36; i += 5) {
        MatrixXd plus = inputs, minus = inputs;
        plus(i, j) += h;
        minus(i, j) -= h;
        const double fd =
            (Weighted(c, plus, d_steer) - Weighted(c, minus, d_steer)) /
            (2 * h);
        EXPECT_NEAR(d_inputs(i, j), fd, 1e-7 * (1.0 + std::abs(fd)));
      }
    }
  }
}

TEST(ControllerTest, CreateChecksOptionsAndShape) {
  const Controller c = Initial(7);
  ControllerOptions wide = c.options();
  wide.hidden_units = 16;
  EXPECT_THAT(Controller::Create(wide, c.network()).status().message(),
              HasSubstr("controller.network: must be 36 inputs, 2 x 16"));
  ControllerOptions bad;
  bad.hidden_units = 0;
  Rng rng(1);
  EXPECT_THAT(
      Controller::CreateInitial(bad, 0.1, rng).status().message(),
      HasSubstr("controller.hidden_units: must be in [1, 1024], got 0"));
  bad = ControllerOptions();
  bad.sensor_range = 0.0;
  EXPECT_THAT(ValidateControllerOptions(bad).message(),
              HasSubstr("controller.sensor_range: must be > 0"));
}

TEST(SteeringPolicyTest, ExactControlMapping) {
  // docs/model.md §10: straight below 0.02, else the sign picks the turn.
  Control c = SteerToControl(0.0199, 0.02, 0.6);
  EXPECT_EQ(c.go, 1);
  EXPECT_EQ(c.turn, 1);
  EXPECT_EQ(c.angle, 0.0);
  c = SteerToControl(-0.0199, 0.02, 0.6);
  EXPECT_EQ(c.turn, 1);
  EXPECT_EQ(c.angle, 0.0);
  c = SteerToControl(0.02, 0.02, 0.6);
  EXPECT_EQ(c.turn, 1);
  EXPECT_EQ(c.angle, 0.02);
  c = SteerToControl(-0.3, 0.02, 0.6);
  EXPECT_EQ(c.go, 1);
  EXPECT_EQ(c.turn, -1);
  EXPECT_EQ(c.angle, 0.3);
  EXPECT_EQ(SteerToControl(-0.7, 0.02, 0.6).angle, 0.6);
}

TEST(SteeringPolicyTest, InputsAreReadingsThenTheLaneDirection) {
  const double readings[3] = {1.0, -2.0, 3.0};
  VectorXd column(5);
  // Heading 0.3 on the lane of heading pi: wrap(pi - 0.3).
  FillControllerInputs(readings, 0.3, kPi, column);
  EXPECT_EQ(column(0), 1.0);
  EXPECT_EQ(column(1), -2.0);
  EXPECT_EQ(column(2), 3.0);
  EXPECT_NEAR(column(3), std::cos(kPi - 0.3), 1e-15);
  EXPECT_NEAR(column(4), std::sin(kPi - 0.3), 1e-15);
}

}  // namespace
}  // namespace roboemu

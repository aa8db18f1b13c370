#include "core/emulator/jacobian_accuracy.h"

#include <cmath>

#include "core/base/thread_pool.h"
#include "core/emulator/emulator_training.h"
#include "core/emulator/test_emulators.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

JacobianAccuracyOptions FewPoints() {
  JacobianAccuracyOptions o;
  o.points = 200;
  o.seed = 3;
  return o;
}

// The model's own central differences, wrapped to return `factor` times
// them.
JacobianFunction ScaledModel(const EmulatorSpec& spec,
                             const JacobianAccuracyOptions& options,
                             double factor) {
  JacobianFunction model = ModelJacobianFunction(spec, options);
  return [model, factor](const Eigen::Ref<const MatrixXd>& rows,
                         std::vector<MatrixXd>* jacobians) {
    absl::Status status = model(rows, jacobians);
    for (MatrixXd& j : *jacobians) j *= factor;
    return status;
  };
}

TEST(JacobianAccuracyTest, TheModelAgainstItselfHasZeroError) {
  const JacobianAccuracyOptions options = FewPoints();
  for (const char* name : {"en1", "en3", "dyn1"}) {
    const EmulatorSpec spec = *StandardEmulatorSpec(name);
    auto accuracy = MeasureJacobianAccuracy(
        spec, ModelJacobianFunction(spec, options), options);
    ASSERT_TRUE(accuracy.ok()) << accuracy.status();
    EXPECT_EQ(accuracy->overall, 0.0) << name;
    EXPECT_EQ(accuracy->relative_rms_error.size(), NumOutputs(spec));
    EXPECT_GT(accuracy->compared, 0) << name;
    // Every (output, input, point) is compared or skipped.
    EXPECT_EQ(accuracy->compared + accuracy->skipped,
              int64_t{NumOutputs(spec)} *
                  static_cast<int64_t>(accuracy->inputs.size()) *
                  options.points)
        << name;
  }
}

TEST(JacobianAccuracyTest, DifferentiatesPosesOnly) {
  const JacobianAccuracyOptions options = FewPoints();
  const EmulatorSpec dyn1 = *StandardEmulatorSpec("dyn1");
  auto dynamics = MeasureJacobianAccuracy(
      dyn1, ModelJacobianFunction(dyn1, options), options);
  ASSERT_TRUE(dynamics.ok()) << dynamics.status();
  EXPECT_EQ(dynamics->inputs, std::vector<int>{2});  // the angle
  const EmulatorSpec en3 = *StandardEmulatorSpec("en3");
  auto sensors = MeasureJacobianAccuracy(
      en3, ModelJacobianFunction(en3, options), options);
  ASSERT_TRUE(sensors.ok()) << sensors.status();
  EXPECT_EQ(static_cast<int>(sensors->inputs.size()), NumInputs(en3));
}

// J = f J_model everywhere: the relative error is |f - 1| per output.
TEST(JacobianAccuracyTest, ScaledDerivativesGiveTheirRelativeError) {
  const JacobianAccuracyOptions options = FewPoints();
  const EmulatorSpec spec = *StandardEmulatorSpec("en1");
  for (double factor : {1.5, 0.0, -1.0}) {
    auto accuracy = MeasureJacobianAccuracy(
        spec, ScaledModel(spec, options, factor), options);
    ASSERT_TRUE(accuracy.ok()) << accuracy.status();
    const double want = std::abs(factor - 1.0);
    EXPECT_NEAR(accuracy->overall, want, 1e-12) << factor;
    for (Eigen::Index o = 0; o < accuracy->relative_rms_error.size(); ++o) {
      if (std::isnan(accuracy->relative_rms_error(o))) continue;
      EXPECT_NEAR(accuracy->relative_rms_error(o), want, 1e-12) << o;
    }
  }
}

// Central differences of an emulator's own outputs (step 1e-6, physical).
JacobianFunction NumericJacobians(const TrainedEmulator& emulator) {
  return [&emulator](const Eigen::Ref<const MatrixXd>& rows,
                     std::vector<MatrixXd>* jacobians) -> absl::Status {
    const double h = 1e-6;
    jacobians->assign(rows.rows(),
                      MatrixXd(emulator.num_outputs(), emulator.num_inputs()));
    MatrixXd up, down;
    for (int i = 0; i < rows.cols(); ++i) {
      MatrixXd moved = rows;
      moved.col(i).array() += h;
      absl::Status status = emulator.Query(moved, &up, nullptr);
      moved.col(i).array() -= 2 * h;
      status.Update(emulator.Query(moved, &down, nullptr));
      if (!status.ok()) return status;
      for (Eigen::Index r = 0; r < rows.rows(); ++r) {
        (*jacobians)[r].col(i) =
            (up.row(r) - down.row(r)).transpose() / (2 * h);
      }
    }
    return absl::OkStatus();
  };
}

// A trained emulator is measured on the poses the model is, with its exact
// Jacobians: as its outputs' own central differences measure it.
TEST(JacobianAccuracyTest, MeasuresATrainedEmulator) {
  const EmulatorSpec spec = test_emulators::TinySpec();
  TrainingOptions o;  // float, 1000 test patterns
  o.algorithm = Algorithm::kAdam;
  o.hidden_units = 12;
  o.training_patterns = 800;
  o.adam_learning_rate = 1e-2;
  o.max_cycles = 300;
  ThreadPool pool(2);
  auto trained =
      TrainEmulator(spec, EmulatorEncoding(), o, &pool, TrainingHooks{});
  ASSERT_TRUE(trained.ok()) << trained.status();
  auto emulator = TrainedEmulator::Create(spec, trained->network);
  ASSERT_TRUE(emulator.ok()) << emulator.status();
  const JacobianAccuracyOptions options = FewPoints();
  auto accuracy = MeasureJacobianAccuracy(**emulator, options);
  auto numeric =
      MeasureJacobianAccuracy(spec, NumericJacobians(**emulator), options);
  auto model = MeasureJacobianAccuracy(
      spec, ModelJacobianFunction(spec, options), options);
  ASSERT_TRUE(accuracy.ok() && numeric.ok() && model.ok())
      << accuracy.status() << numeric.status();
  EXPECT_EQ(accuracy->compared, model->compared);  // the same poses
  EXPECT_GT(accuracy->compared, options.points);   // most of 3 x 200
  ASSERT_EQ(accuracy->relative_rms_error.size(), 1);
  EXPECT_EQ(accuracy->relative_rms_error(0), accuracy->overall);
  EXPECT_GT(accuracy->overall, 0.0);
  EXPECT_NEAR(accuracy->overall, numeric->overall, 1e-5 * accuracy->overall);
}

TEST(JacobianAccuracyTest, RejectsBadOptions) {
  const EmulatorSpec spec = *StandardEmulatorSpec("en1");
  JacobianAccuracyOptions options;
  options.points = 0;
  auto accuracy = MeasureJacobianAccuracy(
      spec, ModelJacobianFunction(spec, options), options);
  EXPECT_EQ(accuracy.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(accuracy.status().message().find("options.points"),
            std::string::npos);
  options = JacobianAccuracyOptions();
  options.jump_margin = 0.0;
  accuracy = MeasureJacobianAccuracy(spec, ModelJacobianFunction(spec, options),
                                     options);
  EXPECT_NE(accuracy.status().message().find("options.jump_margin"),
            std::string::npos);
}

}  // namespace
}  // namespace roboemu

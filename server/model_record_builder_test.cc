#include "server/model_record_builder.h"

#include "core/emulator/emulator_spec.h"
#include "core/emulator/test_emulators.h"
#include "core/emulator/trained_emulator.h"
#include "core/nn/network.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "roboemu/v1/emulators.pb.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::server {
namespace {

using ::roboemu::testing::IsOk;
using ::testing::ElementsAre;

class BuildModelRecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    job_.spec = *StandardEmulatorSpec("en1");
    job_.options.algorithm = Algorithm::kRprop;
    job_.preset = "en1v4";
    record_.id = "job-7";
    record_.display_name = "seven";
    record_.end_time = absl::FromUnixSeconds(1234);
    // en1: 3 inputs (x, y, theta), 34 readings.
    result_.network = test_emulators::ConstantNetwork(3, 2, 34, 1, 0.01);
    result_.cycles = 40;
    result_.train_rms_pct = 1.5;
    result_.test_rms_pct = 1.75;
    result_.elapsed_seconds = 2.5;
    result_.test_rms_pct_per_output = VectorXd::Constant(34, 2.0);
  }

  ResolvedJob job_;
  JobRecord record_;
  TrainingResult result_;
};

TEST_F(BuildModelRecordTest, DescribesTheRunAndStoresTheEmulatorText) {
  auto model = BuildModelRecord(job_, record_, result_, "model-9");
  ASSERT_THAT(model, IsOk());
  EXPECT_EQ(model->id, "model-9");
  EXPECT_EQ(model->job_id, "job-7");
  EXPECT_EQ(model->create_time, absl::FromUnixSeconds(1234));
  v1::Model metadata;
  ASSERT_TRUE(metadata.ParseFromString(model->metadata));
  EXPECT_EQ(metadata.display_name(), "seven");
  EXPECT_EQ(metadata.preset(), "en1v4");
  EXPECT_EQ(metadata.algorithm(), v1::ALGORITHM_RPROP);
  EXPECT_EQ(metadata.kind(), v1::EMULATOR_KIND_SENSORS);
  EXPECT_EQ(metadata.num_inputs(), 3);
  EXPECT_EQ(metadata.num_outputs(), 34);
  EXPECT_EQ(metadata.hidden_units(), 2);
  EXPECT_EQ(metadata.cycles(), 40);
  EXPECT_EQ(metadata.train_rms_pct(), 1.5);
  EXPECT_EQ(metadata.test_rms_pct(), 1.75);
  EXPECT_EQ(metadata.wall_seconds(), 2.5);
  ASSERT_EQ(metadata.test_rms_pct_per_output_size(), 34);
  EXPECT_EQ(metadata.test_rms_pct_per_output(33), 2.0);
  EXPECT_THAT(metadata.input_names(), ElementsAre("x", "y", "theta"));
  auto parsed = TrainedEmulator::Parse(model->emulator);
  ASSERT_THAT(parsed, IsOk());
  EXPECT_EQ((*parsed)->Serialize(), model->emulator);
}

TEST_F(BuildModelRecordTest, ANetworkThatDoesNotFitTheEmulatorIsAnError) {
  result_.network = test_emulators::ConstantNetwork(3, 2, 5, 1, 0.01);
  EXPECT_FALSE(BuildModelRecord(job_, record_, result_, "model-9").ok());
}

}  // namespace
}  // namespace roboemu::server

#include "api/model_conversions.h"

#include "core/emulator/emulator_spec.h"
#include "core/emulator/test_emulators.h"
#include "core/nn/network.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::api {
namespace {

using ::roboemu::testing::IsOk;

TEST(NetworkShapeToProtoTest, ReportsQueryWidthsShapeAndEncoding) {
  const EmulatorEncoding encoding = test_emulators::MakeEncoding(
      EmulatorForm::kPerSensor, /*cos_sin=*/true, /*relative=*/false);
  auto emulator =
      TrainedEmulator::Create(*StandardEmulatorSpec("en1"), encoding,
                              test_emulators::ConstantNetwork(4, 3, 1, 2, 0.1));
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
}  // namespace roboemu::api

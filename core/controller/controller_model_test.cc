#include "core/controller/controller_model.h"

#include <string>

#include "core/base/random.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

using ::testing::HasSubstr;

std::shared_ptr<const ControllerModel> RandomModel() {
  ControllerOptions options;
  options.hidden_units = 5;
  options.hidden_layers = 2;
  Rng rng(3);
  absl::StatusOr<Controller> c = Controller::CreateInitial(options, 0.3, rng);
  EXPECT_TRUE(c.ok()) << c.status();
  return *ControllerModel::Create("follow_wall", *std::move(c));
}

TEST(ControllerModelTest, TextGivesBackTheSameBits) {
  const auto model = RandomModel();
  const std::string text = model->Serialize();
  EXPECT_TRUE(ControllerModel::IsControllerText(text));
  absl::StatusOr<std::shared_ptr<const ControllerModel>> back =
      ControllerModel::Parse(text);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ((*back)->task(), "follow_wall");
  const NetworkWeights& a = model->controller().network();
  const NetworkWeights& b = (*back)->controller().network();
  EXPECT_EQ(b.num_inputs, 36);
  EXPECT_EQ(b.hidden_units, 5);
  EXPECT_EQ(b.hidden_layers, 2);
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ((*back)->controller().options().max_steer,
            model->controller().options().max_steer);
  EXPECT_EQ((*back)->Serialize(), text);
}

TEST(ControllerModelTest, CorruptTextIsDataLoss) {
  std::string text = RandomModel()->Serialize();
  const size_t at = text.find("hidden_units 5");
  ASSERT_NE(at, std::string::npos);
  text[at + 13] = '6';
  absl::StatusOr<std::shared_ptr<const ControllerModel>> bad =
      ControllerModel::Parse(text);
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(bad.status().message(), HasSubstr("checksum"));
  EXPECT_EQ(ControllerModel::Parse("roboemu-emulator 4\n").status().code(),
            absl::StatusCode::kDataLoss);
  EXPECT_FALSE(ControllerModel::IsControllerText("roboemu-emulator 4\n"));
}

TEST(ControllerModelTest, TaskNameIsChecked) {
  Rng rng(1);
  EXPECT_EQ(
      ControllerModel::Create("two words", *Controller::CreateInitial(
                                               ControllerOptions(), 0.1, rng))
          .status()
          .code(),
      absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace roboemu

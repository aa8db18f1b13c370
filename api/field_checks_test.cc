#include "api/field_checks.h"

#include <limits>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "roboemu/v1/simulator.pb.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::api {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::testing::StartsWith;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(CheckFiniteTest, NamesNestedAndRepeatedFields) {
  v1::SimulateSensorsRequest request;
  request.add_scenes();
  v1::Scene* scene = request.add_scenes();
  scene->add_obstacles();
  scene->add_obstacles()->set_theta(kNaN);
  EXPECT_THAT(
      CheckFinite(request, ""),
      StatusIs(absl::StatusCode::kInvalidArgument,
               StartsWith("scenes[1].obstacles[1].theta: must be finite")));
  EXPECT_THAT(CheckFinite(v1::SimulateSensorsRequest(), ""), IsOk());
}

}  // namespace
}  // namespace roboemu::api

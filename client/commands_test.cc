#include <string>

#include "client/csv.h"
#include "client/render_command.h"
#include "client/simulate_command.h"
#include "client/svg.h"
#include "core/world/dynamics.h"
#include "core/world/sensors.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu::client {
namespace {

using ::testing::HasSubstr;

TEST(SimulateSensorsTest, MatchesSensorModel) {
  SimulateOptions o;
  o.env = "l_shape";
  o.obstacles = 1;
  ASSERT_TRUE(ResolveModelFlags(&o.model).ok());
  auto out = SimulateSensors(
      o, "x,y,theta,ox1,oy1,otheta1\n1,2,0.3,4,2,1\n2,1,-2,0,0,0\n");
  ASSERT_TRUE(out.ok()) << out.status();
  std::vector<std::string> header;
  for (int i = 0; i < 34; ++i) header.push_back("r" + std::to_string(i));
  auto table = ParseNumericCsv(*out, header);
  ASSERT_TRUE(table.ok()) << table.status();
  ASSERT_EQ(table->rows.rows(), 2);
  const SensorModel m =
      *SensorModel::Create(VehicleGeometry(), LShapedWall(0.5));
  std::vector<double> r(34);
  m.ComputeReadings({1, 2, 0.3}, {{4, 2, 1}}, absl::MakeSpan(r));
  for (int i = 0; i < 34; ++i) EXPECT_EQ(table->rows(0, i), r[i]);
  m.ComputeReadings({2, 1, -2}, {{0, 0, 0}}, absl::MakeSpan(r));
  for (int i = 0; i < 34; ++i) EXPECT_EQ(table->rows(1, i), r[i]);
}

TEST(SimulateSensorsTest, GeometryFlagsApply) {
  SimulateOptions o;
  o.model.vehicle.front_sensors = 2;
  o.model.vehicle.rear_sensors = 0;
  o.model.wall_thickness = 1.0;
  ASSERT_TRUE(ResolveModelFlags(&o.model).ok());
  auto out = SimulateSensors(o, "x,y,theta\n0,2,0\n");
  ASSERT_TRUE(out.ok());
  // 26 readings; the right ones see the wall face y = 1 at 2 - 1 - 0.5.
  EXPECT_EQ(out->substr(0, 3), "r0,");
  EXPECT_THAT(*out, HasSubstr("r25\n0.5,"));
}

TEST(SimulateDynamicsTest, MatchesModelAndValidates) {
  SimulateOptions o;
  o.model.steering = "ackermann";
  ASSERT_TRUE(ResolveModelFlags(&o.model).ok());
  auto out = SimulateDynamics(o, "go,turn,angle\n1,-1,0.3\n0,1,0.2\n");
  ASSERT_TRUE(out.ok()) << out.status();
  auto table = ParseNumericCsv(*out, {"forward", "left", "dtheta"});
  ASSERT_TRUE(table.ok());
  const Movement m = ComputeMovement(o.model.dynamics, {1, -1, 0.3});
  EXPECT_EQ(table->rows(0, 0), m.forward);
  EXPECT_EQ(table->rows(0, 1), m.left);
  EXPECT_EQ(table->rows(0, 2), m.dtheta);
  EXPECT_EQ(table->rows(1, 0), 0.0);
  auto bad = SimulateDynamics(o, "go,turn,angle\n1,1,0.1\n1,0,0.1\n");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(std::string(bad.status().message()),
              HasSubstr("line 3, column 2"));
  bad = SimulateDynamics(o, "go,turn,angle\n0.5,1,0.1\n");
  EXPECT_THAT(std::string(bad.status().message()),
              HasSubstr("line 2, column 1"));
  bad = SimulateDynamics(o, "go,turn,angle\n1,1,0.9\n");
  EXPECT_THAT(std::string(bad.status().message()),
              HasSubstr("line 2, column 3"));
}

TEST(ModelFlagsTest, ResolveValidates) {
  ModelFlags f;
  f.vehicle.width = -1;
  EXPECT_EQ(ResolveModelFlags(&f).message(),
            "vehicle.width: must be > 0, got -1");
  ModelFlags g;
  g.steering = "tank";
  EXPECT_FALSE(ResolveModelFlags(&g).ok());
}

TEST(RenderTest, SceneHasTitledBeamsAndLegend) {
  RenderOptions o;
  o.env = "l_shape";
  o.pose = {1.5, 2, 0.3};
  o.obstacles = {{4, 2.5, 1.2}};
  ASSERT_TRUE(ResolveModelFlags(&o.model).ok());
  auto svg = RenderScene(o);
  ASSERT_TRUE(svg.ok()) << svg.status();
  int beams = 0;
  for (size_t pos = 0;
       (pos = svg->find("class=\"beam\"", pos)) != std::string::npos; ++pos) {
    ++beams;
  }
  EXPECT_EQ(beams, 34);
  EXPECT_THAT(*svg, HasSubstr("<title>sensor 33 (rear 4): "));
  EXPECT_THAT(*svg, HasSubstr("id=\"legend\""));
  EXPECT_THAT(*svg, HasSubstr("viewBox=\""));
  EXPECT_FALSE(ParsePose("1,2", "--pose").ok());
  EXPECT_FALSE(ParsePose("1,2,nan", "--pose").ok());
  EXPECT_TRUE(ParsePose("1, 2, -3.5", "--pose").ok());
}

TEST(SvgWriterTest, FlipsYAndEscapes) {
  SvgWriter svg(0, 0, 10, 5, 200);
  svg.Line({1, 2}, {3, 4}, SvgStyle(), "a<b & \"c\"");
  const std::string s = svg.ToString();
  EXPECT_THAT(s, HasSubstr("viewBox=\"0 -5 10 5\""));
  EXPECT_THAT(s, HasSubstr("height=\"100\""));
  EXPECT_THAT(s, HasSubstr("y1=\"-2\""));
  EXPECT_THAT(s, HasSubstr("<title>a&lt;b &amp; &quot;c&quot;</title>"));
}

}  // namespace
}  // namespace roboemu::client

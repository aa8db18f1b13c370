// Runs the real `roboemu` binary.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "absl/strings/str_cat.h"
#include "client/simulate_command.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/cli_runner.h"
#include "tests/testing/temp_dir.h"

namespace roboemu::client {
namespace {

using ::roboemu::testing::ReadFile;
using ::roboemu::testing::WriteFile;
using ::testing::HasSubstr;

using ::roboemu::testing::CliResult;

// Runs `roboemu args < input`.
CliResult RunCli(const std::string& args, const std::string& input) {
  roboemu::testing::CliOptions options;
  options.stdin_text = input;
  return roboemu::testing::RunCli(roboemu::testing::SplitArgs(args), options);
}

TEST(CliTest, SimulateSensorsMatchesLibrary) {
  const std::string input =
      "x,y,theta,ox1,oy1,otheta1\n1,2,0.3,4,2,1\n0.25,0.1,3,2,2,-1\n";
  const CliResult run =
      RunCli("simulate sensors --env l_shape --obstacles 1", input);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  SimulateOptions o;
  o.env = "l_shape";
  o.obstacles = 1;
  ASSERT_TRUE(ResolveModelFlags(&o.model).ok());
  EXPECT_EQ(run.out, *SimulateSensors(o, input));
  EXPECT_EQ(run.err, "");
}

TEST(CliTest, SimulateDynamicsWithFlagsAndFiles) {
  const std::string dir = absl::StrCat(::testing::TempDir(), "/dyn_", getpid());
  const std::string input = "go,turn,angle\n1,1,0.2\n1,-1,0\n0,1,0.5\n";
  WriteFile(dir + "_in.csv", input);
  const std::string out = dir + "_out.csv";
  const CliResult run =
      RunCli(absl::StrCat("simulate dynamics --steering ackermann "
                          "--wheelbase 2 --dist-per-interval 0.5 "
                          "--input ",
                          dir, "_in.csv --output ", out),
             "");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, "");
  SimulateOptions o;
  o.model.steering = "ackermann";
  o.model.dynamics.wheelbase = 2;
  o.model.dynamics.dist_per_interval = 0.5;
  ASSERT_TRUE(ResolveModelFlags(&o.model).ok());
  EXPECT_EQ(ReadFile(out), *SimulateDynamics(o, input));
  EXPECT_THAT(ReadFile(out), HasSubstr("0.5,0,0\n0,0,0\n"));
}

TEST(CliTest, MalformedInputFailsWithLineAndColumn) {
  const struct {
    const char* command;
    const char* input;
    const char* where;
  } cases[] = {
      {"simulate sensors --env straight", "x,y,theta\n1,2,3\n1,abc,3\n",
       "line 3, column 2"},
      {"simulate sensors --env straight", "x,y,theta\n1,2\n", "line 2"},
      {"simulate sensors --env straight", "x,y,theta\n1,inf,2\n",
       "line 2, column 2"},
      {"simulate sensors --env straight", "1,2,3\n", "line 1"},
      {"simulate dynamics", "go,turn,angle\n1,2,0.1\n", "line 2, column 2"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.input);
    const CliResult run = RunCli(c.command, c.input);
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_EQ(run.out, "");
    EXPECT_THAT(run.err, HasSubstr(c.where));
  }
}

TEST(CliTest, OutputFileNotWrittenOnBadInput) {
  const std::string out =
      absl::StrCat(::testing::TempDir(), "/never_written_", getpid(), ".csv");
  std::remove(out.c_str());
  const CliResult run =
      RunCli("simulate sensors --env straight --output " + out,
             "x,y,theta\n1,2,3\n1,2,x\n");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_FALSE(std::ifstream(out).good());
}

TEST(CliTest, UsageErrorsExitTwo) {
  CliResult run = RunCli("simulate sensors --env straight --no-such-flag", "");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "");
  run = RunCli("simulate sensors --env maze", "");
  EXPECT_EQ(run.exit_code, 2);
  run = RunCli("simulate sensors --env straight --vehicle-width -1",
               "x,y,theta\n");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("vehicle.width"));
  run = RunCli("", "");
  EXPECT_EQ(run.exit_code, 2);
}

TEST(CliTest, RenderWritesSvg) {
  const std::string out =
      absl::StrCat(::testing::TempDir(), "/scene_", getpid(), ".svg");
  const CliResult run = RunCli(
      "render --env straight --pose 2,1.5,0.4 --obstacle 4,3,2 "
      "--obstacle 0,3,0 -o " +
          out,
      "");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string svg = ReadFile(out);
  EXPECT_THAT(svg, HasSubstr("<svg "));
  EXPECT_THAT(svg, HasSubstr("obstacle 2 at"));
  const CliResult bad =
      RunCli("render --env straight --pose 2,1.5 -o " + out, "");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--pose"));
}

}  // namespace
}  // namespace roboemu::client

// BuildSweepJobs (the grid) and the --encodings grammar of `roboemu sweep`.
#include "client/sweep_command.h"

#include <string>
#include <vector>

#include "client/encoding_names.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::client {
namespace {

using ::roboemu::testing::StatusIs;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// Every allowed token named in an error message.
auto NamesAllowedTokens() {
  return AllOf(HasSubstr("\"seed\""), HasSubstr("per_sensor"),
               HasSubstr("cos_sin"), HasSubstr("relative"),
               HasSubstr("straight_flag"), HasSubstr("wall_flags"),
               HasSubstr("obstacle_flags"));
}

TEST(SweepEncodingTest, TokensInCanonicalOrder) {
  EXPECT_THAT(
      EncodingTokens(),
      ElementsAre("per_sensor", "per_sensor_split", "cos_sin", "relative",
                  "straight_flag", "wall_flags", "obstacle_flags"));
}

TEST(SweepEncodingTest, SeedIsTheWholeVehicleFormWithEveryFlagFalse) {
  absl::StatusOr<v1::EmulatorEncoding> e =
      ParseEncodingName("seed", "--encodings");
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_EQ(e->form(), v1::EMULATOR_FORM_WHOLE_VEHICLE);
  // Set explicitly to false, so a preset's own encoding is overridden.
  ASSERT_TRUE(e->has_heading_cos_sin());
  ASSERT_TRUE(e->has_relative_obstacles());
  ASSERT_TRUE(e->has_straight_flag());
  ASSERT_TRUE(e->has_wall_flags());
  ASSERT_TRUE(e->has_obstacle_flags());
  EXPECT_FALSE(e->heading_cos_sin());
  EXPECT_FALSE(e->relative_obstacles());
  EXPECT_FALSE(e->straight_flag());
  EXPECT_EQ(EncodingName(*e), "seed");
}

TEST(SweepEncodingTest, EachTokenSetsItsOwnFieldOnly) {
  struct Case {
    const char* item;
    v1::EmulatorForm form;
    // heading_cos_sin, relative_obstacles, straight_flag, wall_flags,
    // obstacle_flags
    bool fields[5];
  };
  constexpr v1::EmulatorForm kWhole = v1::EMULATOR_FORM_WHOLE_VEHICLE;
  const Case cases[] = {
      {"per_sensor", v1::EMULATOR_FORM_PER_SENSOR, {}},
      {"per_sensor_split", v1::EMULATOR_FORM_PER_SENSOR_SPLIT, {}},
      {"cos_sin", kWhole, {true, false, false, false, false}},
      {"relative", kWhole, {false, true, false, false, false}},
      {"straight_flag", kWhole, {false, false, true, false, false}},
      {"wall_flags", kWhole, {false, false, false, true, false}},
      {"obstacle_flags", kWhole, {false, false, false, false, true}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.item);
    absl::StatusOr<v1::EmulatorEncoding> e =
        ParseEncodingName(c.item, "--encodings");
    ASSERT_TRUE(e.ok()) << e.status();
    EXPECT_EQ(e->form(), c.form);
    EXPECT_EQ(e->heading_cos_sin(), c.fields[0]);
    EXPECT_EQ(e->relative_obstacles(), c.fields[1]);
    EXPECT_EQ(e->straight_flag(), c.fields[2]);
    EXPECT_EQ(e->wall_flags(), c.fields[3]);
    EXPECT_EQ(e->obstacle_flags(), c.fields[4]);
    EXPECT_EQ(EncodingName(*e), c.item);
  }
}

TEST(SweepEncodingTest, CombinationsInAnyOrderHaveTheCanonicalName) {
  absl::StatusOr<v1::EmulatorEncoding> e =
      ParseEncodingName("relative+cos_sin+per_sensor", "--encodings");
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_EQ(e->form(), v1::EMULATOR_FORM_PER_SENSOR);
  EXPECT_TRUE(e->heading_cos_sin());
  EXPECT_TRUE(e->relative_obstacles());
  EXPECT_FALSE(e->straight_flag());
  EXPECT_EQ(EncodingName(*e), "per_sensor+cos_sin+relative");

  const struct {
    const char* item;
    const char* name;
  } cases[] = {
      {"cos_sin+per_sensor", "per_sensor+cos_sin"},
      {"straight_flag+relative+cos_sin+per_sensor",
       "per_sensor+cos_sin+relative+straight_flag"},
      {"obstacle_flags+relative+wall_flags+cos_sin+per_sensor",
       "per_sensor+cos_sin+relative+wall_flags+obstacle_flags"},
      {"relative+per_sensor_split+cos_sin",
       "per_sensor_split+cos_sin+relative"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.item);
    e = ParseEncodingName(c.item, "--encodings");
    ASSERT_TRUE(e.ok()) << e.status();
    EXPECT_EQ(EncodingName(*e), c.name);
  }
}

TEST(SweepEncodingTest, TwoFormsAreInvalidArgumentNamingBoth) {
  EXPECT_THAT(
      ParseEncodingName("per_sensor+cos_sin+per_sensor_split", "--encodings"),
      StatusIs(absl::StatusCode::kInvalidArgument,
               "--encodings: \"per_sensor+cos_sin+per_sensor_split\" names "
               "two forms, per_sensor and per_sensor_split"));
}

TEST(SweepEncodingTest, NameOfAnUnsetEncodingIsSeed) {
  EXPECT_EQ(EncodingName(v1::EmulatorEncoding()), "seed");
}

TEST(SweepEncodingTest, UnknownTokenIsInvalidArgumentNamingIt) {
  for (const char* item : {"per_sensor_relative", "per_sensor+cossin", "Seed",
                           "seed+cos_sin", "preset"}) {
    SCOPED_TRACE(item);
    EXPECT_THAT(ParseEncodingName(item, "--encodings"),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         AllOf(StartsWith("--encodings: unknown token"),
                               NamesAllowedTokens())));
  }
  EXPECT_THAT(
      ParseEncodingName("per_sensor+cossin", "--encodings"),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("unknown token \"cossin\" in \"per_sensor+cossin\"")));
  // "seed" stands alone: inside a combination it is an unknown token.
  EXPECT_THAT(ParseEncodingName("seed+cos_sin", "--encodings"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("unknown token \"seed\"")));
}

TEST(SweepEncodingTest, RepeatedTokenIsInvalidArgumentNamingIt) {
  EXPECT_THAT(
      ParseEncodingName("cos_sin+per_sensor+cos_sin", "--encodings"),
      StatusIs(absl::StatusCode::kInvalidArgument,
               AllOf(StartsWith("--encodings: repeated token \"cos_sin\" in "
                                "\"cos_sin+per_sensor+cos_sin\""),
                     NamesAllowedTokens())));
}

TEST(SweepEncodingTest, EmptyTokenIsInvalidArgument) {
  for (const char* item :
       {"", "+", "per_sensor+", "+cos_sin", "cos_sin++relative"}) {
    SCOPED_TRACE(item);
    EXPECT_THAT(ParseEncodingName(item, "--encodings"),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         AllOf(StartsWith("--encodings: empty token"),
                               NamesAllowedTokens())));
  }
}

SweepOptions Grid() {
  SweepOptions o;
  o.emulator = "en1";
  o.hidden = {8, 16};
  o.patterns = {100, 200, 300};
  o.algorithms = {"adam", "lm"};
  o.encodings = {"seed", "cos_sin+per_sensor"};
  o.max_seconds = 3;
  o.max_cycles = 50;
  o.test_patterns = 123;
  o.seed = 7;
  return o;
}

TEST(BuildSweepJobsTest, CartesianProductInRowMajorOrder) {
  const SweepOptions o = Grid();
  absl::StatusOr<std::vector<JobSpec>> jobs = BuildSweepJobs(o);
  ASSERT_TRUE(jobs.ok()) << jobs.status();
  ASSERT_EQ(jobs->size(), 2u * 3u * 2u * 2u);
  size_t i = 0;
  for (int hidden : {8, 16}) {
    for (int patterns : {100, 200, 300}) {
      for (const char* algorithm : {"adam", "lm"}) {
        for (const char* encoding : {"seed", "per_sensor+cos_sin"}) {
          SCOPED_TRACE(i);
          const JobSpec& job = (*jobs)[i++];
          const std::string label =
              std::string("en1 h") + std::to_string(hidden) + " p" +
              std::to_string(patterns) + " " + algorithm + " " + encoding;
          EXPECT_EQ(job.label, label);
          const v1::StartJobRequest& r = job.request;
          EXPECT_EQ(r.display_name(), "sweep " + label);
          EXPECT_EQ(r.standard_emulator(), "en1");
          EXPECT_EQ(r.preset(), "");
          const v1::TrainingOptions& t = r.options();
          EXPECT_EQ(t.hidden_units(), hidden);
          EXPECT_EQ(t.training_patterns(), patterns);
          EXPECT_EQ(t.algorithm(), std::string(algorithm) == "adam"
                                       ? v1::ALGORITHM_ADAM
                                       : v1::ALGORITHM_LEVENBERG_MARQUARDT);
          EXPECT_FALSE(t.has_hidden_layers());  // no --layers: the base's
          ASSERT_TRUE(t.has_encoding());
          EXPECT_EQ(EncodingName(t.encoding()), encoding);
          EXPECT_EQ(t.encoding().form(), std::string(encoding) == "seed"
                                             ? v1::EMULATOR_FORM_WHOLE_VEHICLE
                                             : v1::EMULATOR_FORM_PER_SENSOR);
          EXPECT_EQ(t.encoding().heading_cos_sin(),
                    std::string(encoding) != "seed");
          EXPECT_DOUBLE_EQ(t.max_seconds(), 3);
          EXPECT_EQ(t.max_cycles(), 50);
          EXPECT_EQ(t.test_patterns(), 123);
          EXPECT_EQ(t.seed(), 7u);
        }
      }
    }
  }
}

TEST(BuildSweepJobsTest, EmptyAxesKeepThePresetsValues) {
  SweepOptions o;
  o.preset = "en1v4";
  o.layers = {1, 2};
  absl::StatusOr<std::vector<JobSpec>> jobs = BuildSweepJobs(o);
  ASSERT_TRUE(jobs.ok()) << jobs.status();
  ASSERT_EQ(jobs->size(), 2u);
  // --preset without --emulator: the label names the preset's emulator, and
  // the request names only the preset.
  EXPECT_EQ((*jobs)[0].label, "en1 L1");
  EXPECT_EQ((*jobs)[1].label, "en1 L2");
  for (int k = 0; k < 2; ++k) {
    const v1::StartJobRequest& r = (*jobs)[k].request;
    EXPECT_EQ(r.preset(), "en1v4");
    EXPECT_EQ(r.standard_emulator(), "");
    const v1::TrainingOptions& t = r.options();
    EXPECT_EQ(t.hidden_layers(), k + 1);
    EXPECT_FALSE(t.has_hidden_units());
    EXPECT_FALSE(t.has_training_patterns());
    EXPECT_EQ(t.algorithm(), v1::ALGORITHM_UNSPECIFIED);
    EXPECT_FALSE(t.has_encoding());    // the report's "preset"
    EXPECT_FALSE(t.has_max_cycles());  // --max-cycles 0: the preset's
    EXPECT_DOUBLE_EQ(t.max_seconds(), 60);
    EXPECT_EQ(t.test_patterns(), 1000);
    EXPECT_EQ(t.seed(), 1u);
  }
}

TEST(BuildSweepJobsTest, NoAxesIsOneJob) {
  SweepOptions o;
  o.emulator = "dyn1";
  absl::StatusOr<std::vector<JobSpec>> jobs = BuildSweepJobs(o);
  ASSERT_TRUE(jobs.ok()) << jobs.status();
  ASSERT_EQ(jobs->size(), 1u);
  EXPECT_EQ((*jobs)[0].label, "dyn1");
  EXPECT_EQ((*jobs)[0].request.standard_emulator(), "dyn1");
}

TEST(BuildSweepJobsTest, ErrorsNameTheFlag) {
  EXPECT_THAT(BuildSweepJobs(SweepOptions()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("--emulator or --preset")));

  SweepOptions preset;
  preset.preset = "en1v99";
  EXPECT_THAT(BuildSweepJobs(preset),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(StartsWith("--preset: "), HasSubstr("en1v99"))));

  SweepOptions algorithm = Grid();
  algorithm.algorithms = {"adam", "sgd"};
  EXPECT_THAT(BuildSweepJobs(algorithm),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("--algorithms: unknown algorithm \"sgd\"")));

  SweepOptions encoding = Grid();
  encoding.encodings = {"seed", "per_sensor+per_sensor"};
  EXPECT_THAT(
      BuildSweepJobs(encoding),
      StatusIs(absl::StatusCode::kInvalidArgument,
               StartsWith("--encodings: repeated token \"per_sensor\"")));

  encoding.encodings = {"per_sensor_relative"};
  EXPECT_THAT(
      BuildSweepJobs(encoding),
      StatusIs(
          absl::StatusCode::kInvalidArgument,
          StartsWith("--encodings: unknown token \"per_sensor_relative\"")));
}

}  // namespace
}  // namespace roboemu::client

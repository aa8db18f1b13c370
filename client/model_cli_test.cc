// `roboemu model` against the real server: an emulator's Jacobian error per
// output, measured by the CLI on the exported model, and a controller's
// description.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/emulator/jacobian_accuracy.h"
#include "core/emulator/trained_emulator.h"
#include "gmock/gmock.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "tests/testing/real_server_test.h"

namespace roboemu::client {
namespace {

using ::roboemu::testing::CliResult;
using ::testing::HasSubstr;
using ::testing::Not;

class ModelCliTest : public roboemu::testing::RealServerTest {};

TEST_F(ModelCliTest, JacobianErrorsAreThoseOfTheExportedEmulator) {
  const v1::Job job = TrainTiny();
  // The figures measured here, on the text `export` prints.
  const CliResult exported = Run("export " + job.model_id());
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  absl::StatusOr<std::shared_ptr<const TrainedEmulator>> emulator =
      TrainedEmulator::Parse(exported.out);
  ASSERT_TRUE(emulator.ok()) << emulator.status();
  JacobianAccuracyOptions options;
  options.points = 200;
  absl::StatusOr<JacobianAccuracy> expected =
      MeasureJacobianAccuracy(**emulator, options);
  ASSERT_TRUE(expected.ok()) << expected.status();
  ASSERT_EQ(expected->relative_rms_error.size(), 34);

  const CliResult json = Run("model " + job.model_id() +
                             " --jacobian --jacobian-points 200 "
                             "--json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  google::protobuf::Struct answer;
  ASSERT_TRUE(
      google::protobuf::util::JsonStringToMessage(json.out, &answer).ok())
      << json.out;
  EXPECT_EQ(answer.fields()
                .at("model")
                .struct_value()
                .fields()
                .at("id")
                .string_value(),
            job.model_id());
  const auto& jacobian = answer.fields().at("jacobian").struct_value().fields();
  EXPECT_DOUBLE_EQ(jacobian.at("overall_pct").number_value(),
                   100 * expected->overall);
  EXPECT_EQ(jacobian.at("compared").number_value(), expected->compared);
  EXPECT_EQ(jacobian.at("skipped").number_value(), expected->skipped);
  const auto& per_output =
      jacobian.at("per_output_pct").struct_value().fields();
  ASSERT_EQ(per_output.size(), 34u);
  for (int i = 0; i < 34; ++i) {
    const std::string name = "r" + std::to_string(i);
    ASSERT_TRUE(per_output.contains(name)) << name;
    EXPECT_DOUBLE_EQ(per_output.at(name).number_value(),
                     100 * expected->relative_rms_error(i))
        << name;
  }

  // The text form: the overall figure, then one line per output with its
  // test rms_pct and its Jacobian error.
  const CliResult text =
      Run("model " + job.model_id() + " --jacobian --jacobian-points 200");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr(absl::StrFormat("jacobian_error_pct: %.3f (",
                                                  100 * expected->overall)));
  int output_lines = 0;
  for (absl::string_view line : absl::StrSplit(text.out, '\n')) {
    if (absl::StartsWith(line, "  r")) {
      const std::vector<absl::string_view> fields =
          absl::StrSplit(line, ' ', absl::SkipEmpty());
      ASSERT_EQ(fields.size(), 3u) << line;
      const int i = std::stoi(std::string(fields[0].substr(1)));
      EXPECT_EQ(fields[2],
                absl::StrFormat("%.3f", 100 * expected->relative_rms_error(i)));
      ++output_lines;
    }
  }
  EXPECT_EQ(output_lines, 34);
}

TEST_F(ModelCliTest, ControllerShowsItsShapeAndRefusesJacobian) {
  v1::Job job;
  ASSERT_NO_FATAL_FAILURE(
      RunJob("train-controller --task follow_wall --hidden 4 --stages 3:10 "
             "--scenes 4 --validation-scenes 4 --wait --json",
             &job));
  const CliResult shown = Run("model " + job.model_id());
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_THAT(shown.out, HasSubstr("kind: controller\n"));
  EXPECT_THAT(shown.out, HasSubstr("shape: 36-4-1\n"));
  EXPECT_THAT(shown.out, HasSubstr("task: follow_wall"));
  EXPECT_THAT(shown.out, Not(HasSubstr("rms_pct")));
  ExpectFailure(
      "model " + job.model_id() + " --jacobian", 2,
      HasSubstr("--jacobian: model " + job.model_id() + " is a controller"));
}

}  // namespace
}  // namespace roboemu::client

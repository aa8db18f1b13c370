// End to end: the real `roboemu` binary against the real `roboemu-server`
// on a free loopback port with a temporary store.
#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/csv.h"
#include "gmock/gmock.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"
#include "tests/testing/cli_runner.h"
#include "tests/testing/real_server_test.h"
#include "tests/testing/svg_elements.h"
#include "tests/testing/temp_dir.h"

namespace roboemu::client {
namespace {

using ::roboemu::testing::ReadFile;
using ::roboemu::testing::WriteFile;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

using ::roboemu::testing::CliResult;

std::vector<std::string> SensorNames(int n) {
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back(absl::StrCat("r", i));
  return names;
}

// The lines of `text`, without empty ones.
std::vector<std::string> Lines(const std::string& text) {
  return absl::StrSplit(text, '\n', absl::SkipEmpty());
}

// Expects `out` to be `points` CurvePoint lines of cycles 1, 2, ... (proto
// field names) and then a Job line; returns the job.
v1::Job PointsThenJob(const std::string& out, int points) {
  const std::vector<std::string> lines = Lines(out);
  v1::Job job;
  EXPECT_EQ(lines.size(), static_cast<size_t>(points) + 1) << out;
  if (lines.size() != static_cast<size_t>(points) + 1) return job;
  for (int i = 0; i < points; ++i) {
    v1::CurvePoint point;
    EXPECT_TRUE(
        google::protobuf::util::JsonStringToMessage(lines[i], &point).ok())
        << lines[i];
    EXPECT_EQ(point.cycle(), i + 1);
    EXPECT_THAT(lines[i], HasSubstr("\"train_rms_pct\""));
  }
  EXPECT_TRUE(
      google::protobuf::util::JsonStringToMessage(lines.back(), &job).ok())
      << lines.back();
  return job;
}

// The code of an {"error":{"code":...,"message":...}} line; "" if `line`
// is not one.
std::string ErrorCode(const std::string& line) {
  google::protobuf::Struct parsed;
  if (!google::protobuf::util::JsonStringToMessage(line, &parsed).ok() ||
      parsed.fields().count("error") == 0) {
    return "";
  }
  const google::protobuf::Struct& error =
      parsed.fields().at("error").struct_value();
  if (error.fields().count("message") == 0 ||
      error.fields().at("message").string_value().empty()) {
    return "";
  }
  return error.fields().at("code").string_value();
}

// en1: 12 + 12 + 5 + 5 sensors (docs/model.md §2 defaults).
constexpr int kEn1Sensors = 34;

class RemoteCliTest : public roboemu::testing::RealServerTest {
 protected:
  // The server's outputs for `rows`, straight through gRPC.
  std::vector<std::vector<double>> ServerQuery(
      const std::string& model_id,
      const std::vector<std::vector<double>>& rows) {
    auto stub = v1::Emulators::NewStub(server_->channel());
    v1::QueryRequest request;
    request.set_model_id(model_id);
    for (const auto& row : rows) {
      v1::Row* r = request.add_inputs();
      for (double v : row) r->add_values(v);
    }
    v1::QueryResponse response;
    grpc::ClientContext context;
    const grpc::Status status = stub->Query(&context, request, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    std::vector<std::vector<double>> out;
    for (const v1::Row& r : response.outputs()) {
      out.emplace_back(r.values().begin(), r.values().end());
    }
    return out;
  }
};

TEST_F(RemoteCliTest, TrainWaitJsonReportsFinishedJobWithModel) {
  const v1::Job job = TrainTiny();
  EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(job.cycles(), 30);
  EXPECT_EQ(job.stop_reason(), v1::STOP_REASON_MAX_CYCLES);
  EXPECT_THAT(job.model_id(), Not(::testing::IsEmpty()));
  EXPECT_EQ(job.request().options().hidden_units(), 8);
}

TEST_F(RemoteCliTest, TrainWithoutWaitPrintsTheJobId) {
  CliResult r =
      Run("train --preset en1v4 --hidden 4 --patterns 40 "
          "--max-cycles 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string id(absl::StripAsciiWhitespace(r.out));
  CliResult job = Run(absl::StrCat("job ", id));
  ASSERT_EQ(job.exit_code, 0) << job.err;
  EXPECT_THAT(job.out, HasSubstr(absl::StrCat("id: ", id)));
}

// --encoding names the encoding exactly (every field set); the server
// builds the network for it: en3 per-sensor with cos/sin, the other vehicle
// relative to the beam, one wall flag and 8 obstacle flags has
// 2 + 2 + 4 + 1 + 8 = 17 network inputs and one output per beam.
TEST_F(RemoteCliTest, TrainWithEncodingBuildsThatNetwork) {
  v1::Job job;
  ASSERT_NO_FATAL_FAILURE(
      RunJob("train --preset en3v1 --algorithm adam --encoding "
             "obstacle_flags+wall_flags+relative+cos_sin+per_sensor --hidden 4 "
             "--patterns 20 --test-patterns 20 --max-cycles 3 --wait --json",
             &job));
  EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED);
  const v1::EmulatorEncoding& asked = job.request().options().encoding();
  EXPECT_EQ(asked.form(), v1::EMULATOR_FORM_PER_SENSOR);
  EXPECT_TRUE(asked.has_straight_flag());
  EXPECT_FALSE(asked.straight_flag());
  EXPECT_TRUE(asked.wall_flags());
  EXPECT_TRUE(asked.obstacle_flags());
  CliResult json = Run(absl::StrCat("model --json ", job.model_id()));
  ASSERT_EQ(json.exit_code, 0) << json.err;
  v1::Model model;
  ASSERT_TRUE(
      google::protobuf::util::JsonStringToMessage(json.out, &model).ok());
  EXPECT_EQ(model.num_inputs(), 6);
  EXPECT_EQ(model.num_outputs(), 34);
  EXPECT_EQ(model.network_inputs(), 17);
  EXPECT_EQ(model.network_outputs(), 1);
  EXPECT_TRUE(model.encoding().wall_flags());
  EXPECT_TRUE(model.encoding().obstacle_flags());

  ExpectFailure("train --preset en3v1 --encoding per_sensor+flags", 2,
                HasSubstr("--encoding: unknown token \"flags\""));
  // Well-formed but not for this emulator: the server names the field.
  ExpectFailure("train --preset en3v1 --encoding wall_flags", 1,
                AllOf(HasSubstr("INVALID_ARGUMENT"),
                      HasSubstr("options.encoding.wall_flags")));
}

TEST_F(RemoteCliTest, JobsJobModelsModel) {
  const v1::Job job = TrainTiny();
  CliResult jobs = Run("jobs");
  ASSERT_EQ(jobs.exit_code, 0) << jobs.err;
  EXPECT_THAT(jobs.out, HasSubstr(job.id()));
  EXPECT_THAT(jobs.out, HasSubstr("succeeded"));
  // The state filter excludes it.
  CliResult running = Run("jobs --state running");
  ASSERT_EQ(running.exit_code, 0) << running.err;
  EXPECT_THAT(running.out, Not(HasSubstr(job.id())));

  CliResult one = Run(absl::StrCat("job ", job.id()));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_THAT(one.out, HasSubstr("state: succeeded"));
  EXPECT_THAT(one.out, HasSubstr(absl::StrCat("model: ", job.model_id())));

  CliResult models = Run("models");
  ASSERT_EQ(models.exit_code, 0) << models.err;
  EXPECT_THAT(models.out, HasSubstr(job.model_id()));
  EXPECT_THAT(models.out, HasSubstr("3-8-34"));

  CliResult model = Run(absl::StrCat("model ", job.model_id()));
  ASSERT_EQ(model.exit_code, 0) << model.err;
  EXPECT_THAT(model.out, HasSubstr("per-output test rms_pct:"));
  // One breakdown line per sensor.
  for (const std::string& name : SensorNames(kEn1Sensors)) {
    EXPECT_THAT(model.out, HasSubstr(absl::StrCat("  ", name, " ")));
  }
  v1::Model parsed;
  CliResult json = Run(absl::StrCat("model --json ", job.model_id()));
  ASSERT_TRUE(
      google::protobuf::util::JsonStringToMessage(json.out, &parsed).ok());
  EXPECT_EQ(parsed.test_rms_pct_per_output_size(), kEn1Sensors);
}

TEST_F(RemoteCliTest, QueryOnePoseMatchesServerOutputs) {
  const v1::Job job = TrainTiny();
  CliResult r =
      Run(absl::StrCat("query ", job.model_id(), " --pose 1.25,2,0.3"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto table = ParseNumericCsv(r.out, SensorNames(kEn1Sensors));
  ASSERT_TRUE(table.ok()) << table.status();
  ASSERT_EQ(table->rows.rows(), 1);
  const auto expected = ServerQuery(job.model_id(), {{1.25, 2, 0.3}});
  ASSERT_EQ(expected.size(), 1u);
  for (int i = 0; i < kEn1Sensors; ++i) {
    EXPECT_EQ(table->rows(0, i), expected[0][i]) << "r" << i;  // %.17g exact
  }
}

TEST_F(RemoteCliTest, QueryCsvHasSimulateShapeAndServerValues) {
  const v1::Job job = TrainTiny();
  const std::string in = dir_.File("in.csv");
  WriteFile(in, "x,y,theta\n1,2,0.3\n2.5,1.5,-0.2\n0,3,3\n");
  CliResult sim = Run(absl::StrCat("simulate sensors --env straight -i ", in),
                      /*with_server=*/false);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  CliResult q = Run(absl::StrCat("query ", job.model_id(), " --input ", in));
  ASSERT_EQ(q.exit_code, 0) << q.err;
  // Same header line and row count as `roboemu simulate`.
  const std::vector<std::string> sim_lines =
      absl::StrSplit(sim.out, '\n', absl::SkipEmpty());
  const std::vector<std::string> q_lines =
      absl::StrSplit(q.out, '\n', absl::SkipEmpty());
  ASSERT_EQ(sim_lines.size(), 4u);
  ASSERT_EQ(q_lines.size(), sim_lines.size());
  EXPECT_EQ(q_lines[0], sim_lines[0]);
  auto table = ParseNumericCsv(q.out, SensorNames(kEn1Sensors));
  ASSERT_TRUE(table.ok()) << table.status();
  const auto expected =
      ServerQuery(job.model_id(), {{1, 2, 0.3}, {2.5, 1.5, -0.2}, {0, 3, 3}});
  ASSERT_EQ(expected.size(), 3u);
  for (int r = 0; r < 3; ++r) {
    for (int i = 0; i < kEn1Sensors; ++i) {
      EXPECT_EQ(table->rows(r, i), expected[r][i]) << r << "," << i;
    }
  }
  // From stdin too.
  const std::string out = dir_.File("stdin_out.txt");
  const CliResult piped =
      Run(absl::StrCat("query ", job.model_id(), " -i - -o ", out),
          /*with_server=*/true, ReadFile(in));
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(ReadFile(out), q.out);
}

// 30,000 rows answer 8 MB, beyond a unary call's 4 MB: the CLI streams
// them (QueryStream) and prints every row.
TEST_F(RemoteCliTest, QueryOfA30000RowCsvAnswersEveryRow) {
  const v1::Job job = TrainTiny();
  const std::string in = dir_.File("big.csv");
  std::string csv = "x,y,theta\n";
  auto row = [](int r) {
    return std::vector<double>{0.5 + (r % 300) * 0.01, 1.0 + (r % 7) * 0.25,
                               -3.0 + (r % 600) * 0.01};
  };
  for (int r = 0; r < 30000; ++r) {
    const std::vector<double> v = row(r);
    absl::StrAppend(&csv, v[0], ",", v[1], ",", v[2], "\n");
  }
  WriteFile(in, csv);
  const std::string out = dir_.File("big_out.csv");
  CliResult q =
      Run(absl::StrCat("query ", job.model_id(), " -i ", in, " -o ", out));
  ASSERT_EQ(q.exit_code, 0) << q.err;
  auto table = ParseNumericCsv(ReadFile(out), SensorNames(kEn1Sensors));
  ASSERT_TRUE(table.ok()) << table.status();
  ASSERT_EQ(table->rows.rows(), 30000);
  const std::vector<int> sample = {0, 12345, 29999};
  std::vector<std::vector<double>> inputs;
  for (int r : sample) inputs.push_back(row(r));
  const auto expected = ServerQuery(job.model_id(), inputs);
  ASSERT_EQ(expected.size(), sample.size());
  for (size_t k = 0; k < sample.size(); ++k) {
    for (int i = 0; i < kEn1Sensors; ++i) {
      EXPECT_DOUBLE_EQ(table->rows(sample[k], i), expected[k][i])
          << sample[k] << "," << i;
    }
  }
}

TEST_F(RemoteCliTest, QueryJacobianAddsColumns) {
  const v1::Job job = TrainTiny();
  CliResult r =
      Run(absl::StrCat("query ", job.model_id(), " --pose 1,2,0 --jacobian"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines =
      absl::StrSplit(r.out, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<std::string> header = absl::StrSplit(lines[0], ',');
  ASSERT_EQ(header.size(), static_cast<size_t>(kEn1Sensors * (1 + 3)));
  EXPECT_EQ(header[kEn1Sensors], "dr0/dx");
  EXPECT_EQ(header.back(), "dr33/dtheta");
}

TEST_F(RemoteCliTest, ExportImportRoundTripQueriesIdentically) {
  const v1::Job job = TrainTiny();
  const std::string file = dir_.File("model.txt");
  CliResult ex = Run(absl::StrCat("export ", job.model_id(), " -o ", file));
  ASSERT_EQ(ex.exit_code, 0) << ex.err;
  EXPECT_THAT(ReadFile(file), ::testing::StartsWith("roboemu-emulator 4"));
  CliResult im = Run(absl::StrCat("import ", file));
  ASSERT_EQ(im.exit_code, 0) << im.err;
  const std::string imported(absl::StripAsciiWhitespace(im.out));
  EXPECT_NE(imported, job.model_id());
  const std::string in = dir_.File("in.csv");
  WriteFile(in, "x,y,theta\n1,2,0.3\n2.5,1.5,-0.2\n");
  CliResult a = Run(absl::StrCat("query ", job.model_id(), " -i ", in));
  CliResult b = Run(absl::StrCat("query ", imported, " -i ", in));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
}

TEST_F(RemoteCliTest, PlotWritesWellFormedSvg) {
  const v1::Job a = TrainTiny();
  const v1::Job b = TrainTiny();
  const std::string svg = dir_.File("curves.svg");
  CliResult r = Run(absl::StrCat("plot ", a.id(), " ", b.id(), " -o ", svg));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Two jobs, train and test each: four titled curves.
  const std::vector<std::string> titles =
      roboemu::testing::SvgTitles(dir_, svg, "polyline", "curve");
  ASSERT_THAT(titles, ::testing::SizeIs(4));
  EXPECT_THAT(titles, ::testing::Contains(::testing::StartsWith(a.id())));
  EXPECT_THAT(titles, ::testing::Contains(::testing::StartsWith(b.id())));
}

TEST_F(RemoteCliTest, RenderModelDrawsBothReadings) {
  const v1::Job job = TrainTiny();
  const std::string svg = dir_.File("scene.svg");
  CliResult r = Run(absl::StrCat("render --model ", job.model_id(),
                                 " --pose 1.5,2,0.3 -o ", svg));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(
      roboemu::testing::SvgTitles(dir_, svg, "line", "model-beam"),
      AllOf(::testing::SizeIs(34),
            ::testing::Each(AllOf(HasSubstr("model"), HasSubstr("emulator")))));
  EXPECT_THAT(
      roboemu::testing::SvgTitles(dir_, svg, "circle", "emulator-reading"),
      ::testing::SizeIs(34));
}

TEST_F(RemoteCliTest, WatchFinishedJobPrintsCurveAndExits) {
  const v1::Job job = TrainTiny();
  CliResult r = Run(absl::StrCat("watch ", job.id()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Not a TTY: one plain line per cycle, then the chart and a summary.
  EXPECT_THAT(r.out, HasSubstr("cycle      1 "));
  EXPECT_THAT(r.out, HasSubstr("cycle     30 "));
  EXPECT_THAT(r.out, HasSubstr("* train rms_pct"));
  EXPECT_THAT(r.out, HasSubstr(absl::StrCat("job ", job.id(), " succeeded")));
  EXPECT_THAT(r.out, Not(HasSubstr("\x1b[")));
}

TEST_F(RemoteCliTest, StopFinishedJobIsANoOp) {
  const v1::Job job = TrainTiny();
  CliResult r = Run(absl::StrCat("stop ", job.id()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("succeeded"));
}

// One JSON object a line: the 30 recorded points in order, then the job.
TEST_F(RemoteCliTest, WatchJsonPrintsEveryPointThenTheJob) {
  const v1::Job job = TrainTiny();
  CliResult r = Run(absl::StrCat("watch ", job.id(), " --json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const v1::Job last = PointsThenJob(r.out, 30);
  EXPECT_EQ(last.id(), job.id());
  EXPECT_EQ(last.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(last.model_id(), job.model_id());
}

TEST_F(RemoteCliTest, TrainWatchJsonPrintsEveryPointThenTheJob) {
  CliResult r =
      Run("train --preset en1v4 --hidden 4 --patterns 40 --test-patterns 20 "
          "--max-cycles 5 --watch --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const v1::Job job = PointsThenJob(r.out, 5);
  EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(job.cycles(), 5);
}

// Not a terminal: a thousand cycles give a line for the first, at most one
// a second after it, and one for the last.
TEST_F(RemoteCliTest, TrainWatchIntoAPipePrintsAtMostALineASecond) {
  CliResult r =
      Run("train --preset en1v4 --hidden 4 --patterns 40 --test-patterns 20 "
          "--max-cycles 1000 --watch");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int lines = 0;
  for (const std::string& line : Lines(r.out)) {
    lines += absl::StartsWith(line, "cycle ");
  }
  const v1::Job job = [&] {
    CliResult jobs = Run("jobs --limit 1 --json");
    v1::ListJobsResponse response;
    EXPECT_TRUE(
        google::protobuf::util::JsonStringToMessage(jobs.out, &response).ok());
    return response.jobs(0);
  }();
  EXPECT_EQ(job.cycles(), 1000);
  EXPECT_GE(lines, 2);
  EXPECT_LE(lines, 2 + std::ceil(job.elapsed_seconds())) << r.out;
  EXPECT_THAT(r.out, HasSubstr("cycle   1000 "));
}

TEST_F(RemoteCliTest, TrainControllerWaitsWatchesAndNamesBadFlags) {
  const std::string tiny =
      "train-controller --task follow_wall --hidden 4 --layers 1 "
      "--stages 3:10 --scenes 2 --task-steps 30 --validation-scenes 4 "
      "--report-every 1 --seed 3";
  v1::Job job;
  ASSERT_NO_FATAL_FAILURE(RunJob(tiny + " --wait --json", &job));
  EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(job.cycles(), 3);
  EXPECT_EQ(job.request().controller().sensors(), "analytical");
  EXPECT_EQ(job.request().controller().stages(0).rollout_steps(), 10);
  EXPECT_THAT(job.model_id(), Not(::testing::IsEmpty()));

  CliResult watched = Run(tiny + " --watch");
  ASSERT_EQ(watched.exit_code, 0) << watched.err;
  EXPECT_THAT(watched.out, HasSubstr("step      3  cost "));
  EXPECT_THAT(watched.out, HasSubstr("success "));

  ExpectFailure("train-controller --task follow_wall --stages 3 --wait", 2,
                HasSubstr("--stages: must be STEPS:K"));
  ExpectFailure(tiny + " --sensors model-nope", 1,
                HasSubstr("controller.sensors: no model"));
}

TEST_F(RemoteCliTest, EvaluateAndRolloutAControllerBesideTheRule) {
  v1::Job job;
  ASSERT_NO_FATAL_FAILURE(
      RunJob("train-controller --task follow_wall --hidden 4 --layers 1 "
             "--stages 2:10 --scenes 2 --task-steps 30 --validation-scenes 4 "
             "--wait --json",
             &job));
  const std::string& id = job.model_id();

  CliResult table = Run(absl::StrCat("evaluate ", id, " --analytical ", id,
                                     " --scenes 20 --seed 4"));
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("task follow_wall, 20 fresh scenes"));
  EXPECT_THAT(table.out, HasSubstr(absl::StrCat(id, " (analytical)")));
  EXPECT_THAT(table.out, HasSubstr("rule baseline"));
  // The rule succeeds on most scenes (the core tests bound it on more);
  // its row is the same whatever the controller.
  CliResult json = Run(absl::StrCat("evaluate ", id,
                                    " --scenes 20 --seed 4 "
                                    "--json"));
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_THAT(json.out, HasSubstr("\"name\":\"rule baseline\""));
  EXPECT_THAT(json.out, HasSubstr("\"scenes\":20"));

  const std::string svg = dir_.File("runs.svg");
  CliResult drawn = Run(absl::StrCat("rollout ", id, " --scenes 3 -o ", svg));
  ASSERT_EQ(drawn.exit_code, 0) << drawn.err;
  EXPECT_THAT(drawn.out, HasSubstr("scene  2"));
  // Three scenes of one vehicle: three scene groups, three paths.
  EXPECT_THAT(roboemu::testing::SvgTitles(dir_, svg, "polyline", "path"),
              ::testing::SizeIs(3));
  EXPECT_THAT(roboemu::testing::SvgTitles(dir_, svg, "g", "scene"),
              ::testing::SizeIs(3));
  const std::string animated = dir_.File("one.svg");
  ASSERT_EQ(
      Run(absl::StrCat("rollout ", id, " --animate -o ", animated)).exit_code,
      0);
  std::ifstream in(animated);
  const std::string text((std::istreambuf_iterator<char>(in)),
                         std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("<animate attributeName=\"points\""));

  CliResult not_controller = Run("evaluate model-nope");
  EXPECT_EQ(not_controller.exit_code, 1);
}

TEST_F(RemoteCliTest, DeleteJobAndModel) {
  const v1::Job job = TrainTiny();
  CliResult r = Run(absl::StrCat("delete model ", job.model_id()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, absl::StrCat("deleted model ", job.model_id(), "\n"));
  CliResult gone = Run(absl::StrCat("model ", job.model_id()));
  EXPECT_EQ(gone.exit_code, 1);
  EXPECT_THAT(gone.err, HasSubstr("NOT_FOUND"));

  r = Run(absl::StrCat("delete job ", job.id(), " --json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  v1::DeleteJobRequest echoed;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &echoed).ok())
      << r.out;
  EXPECT_EQ(echoed.job_id(), job.id());
  gone = Run(absl::StrCat("job ", job.id()));
  EXPECT_EQ(gone.exit_code, 1);
  EXPECT_THAT(gone.err, HasSubstr("NOT_FOUND"));

  ExpectFailure(absl::StrCat("delete job ", job.id()), 1,
                HasSubstr("NOT_FOUND"));
  EXPECT_EQ(Run("delete").exit_code, 2);
  EXPECT_EQ(Run("delete job").exit_code, 2);

  // A job still running is not deleted.
  CliResult started = Run(
      "train --preset en1v4 --hidden 4 --patterns 40 --max-cycles 100000000 "
      "--report-every 1000");
  ASSERT_EQ(started.exit_code, 0) << started.err;
  const std::string running(absl::StripAsciiWhitespace(started.out));
  ExpectFailure(absl::StrCat("delete job ", running), 1,
                HasSubstr("FAILED_PRECONDITION"));
  EXPECT_EQ(Run(absl::StrCat("stop ", running)).exit_code, 0);
}

// With --json a failed command also prints an error object on stdout; the
// exit codes stay 2 for usage, 1 for the server and the connection.
TEST_F(RemoteCliTest, JsonErrorsAreObjectsOnStdout) {
  CliResult missing = Run("model no-such-model --json");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.err, HasSubstr("roboemu: NOT_FOUND: "));
  ASSERT_EQ(Lines(missing.out).size(), 1u) << missing.out;
  EXPECT_EQ(ErrorCode(missing.out), "NOT_FOUND") << missing.out;

  CliResult usage = Run("query m --pose 1,2 --json");
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_THAT(usage.err, HasSubstr("--pose"));
  EXPECT_EQ(ErrorCode(usage.out), "INVALID_ARGUMENT") << usage.out;

  CliResult flag = Run("jobs --no-such-flag --json");
  EXPECT_EQ(flag.exit_code, 2);
  EXPECT_EQ(ErrorCode(flag.out), "INVALID_ARGUMENT") << flag.out;

  CliResult unreachable = Run("jobs --json --server 127.0.0.1:1", false);
  EXPECT_EQ(unreachable.exit_code, 1);
  EXPECT_EQ(ErrorCode(unreachable.out), "UNAVAILABLE") << unreachable.out;

  CliResult watch = Run("watch no-such-job --json");
  EXPECT_EQ(watch.exit_code, 1);
  EXPECT_EQ(ErrorCode(watch.out), "NOT_FOUND") << watch.out;

  // Without --json stdout stays empty.
  EXPECT_EQ(Run("model no-such-model").out, "");
}

// The client and the server name the same mistake with the same code.
TEST_F(RemoteCliTest, UnknownPresetIsInvalidArgumentNamingTheFlag) {
  ExpectFailure("train --preset nope", 2,
                AllOf(HasSubstr("roboemu: INVALID_ARGUMENT: --preset: "),
                      HasSubstr("\"nope\""),
                      HasSubstr("en1v4")));  // the presets it knows
  auto stub = v1::Trainer::NewStub(server_->channel());
  v1::StartJobRequest request;
  request.set_preset("nope");
  v1::StartJobResponse response;
  grpc::ClientContext context;
  EXPECT_EQ(stub->StartJob(&context, request, &response).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(RemoteCliTest, ExitCodes) {
  EXPECT_EQ(Run("no-such-command", false).exit_code, 2);
  EXPECT_EQ(Run("jobs --no-such-flag").exit_code, 2);
  EXPECT_EQ(Run("train").exit_code, 2);  // neither preset nor emulator
  EXPECT_EQ(Run("train --preset no_such_preset").exit_code, 2);
  EXPECT_EQ(Run("query m --pose 1,2").exit_code, 2);
  EXPECT_EQ(Run("jobs --help", false).exit_code, 0);

  ExpectFailure("model no-such-model", 1, HasSubstr("NOT_FOUND"));
  ExpectFailure("watch no-such-job", 1, HasSubstr("NOT_FOUND"));

  // Port 1 on loopback: nothing listens there.
  ExpectFailure("jobs --server 127.0.0.1:1", 1,
                HasSubstr("cannot reach server at 127.0.0.1:1"),
                /*with_server=*/false);
}

}  // namespace
}  // namespace roboemu::client

// Every RPC of the in-process server: success, each error code it returns,
// and concurrent clients.
#include "tests/testing/test_server.h"

#include <grpcpp/client_context.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/support/byte_buffer.h>

#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/synchronization/notification.h"
#include "core/emulator/trained_emulator.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/grpc_matchers.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/trainer_calls.h"

namespace roboemu::testing {
namespace {

using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;
using ::testing::SizeIs;
using ::testing::StartsWith;

v1::StartJobRequest SmallJob(int64_t cycles, uint64_t seed = 1) {
  v1::StartJobRequest request;
  request.set_preset("en1v4");
  request.mutable_options()->set_hidden_units(4);
  request.mutable_options()->set_training_patterns(40);
  request.mutable_options()->set_test_patterns(40);
  request.mutable_options()->set_max_cycles(cycles);
  // A "forever" job reports sparsely enough to fit the server's
  // max_curve_points_per_job (100000 by default).
  request.mutable_options()->set_report_every(cycles > 100000 ? 1000 : 1);
  request.mutable_options()->set_seed(seed);
  request.set_display_name("small");
  return request;
}

class TestServerTest : public ::testing::Test {
 protected:
  TestServer server_;
};

TEST_F(TestServerTest, StartWatchGetListSucceeds) {
  auto trainer = server_.trainer();
  const std::string id = StartJob(trainer.get(), SmallJob(15));
  ASSERT_FALSE(id.empty());
  v1::Job final_job;
  std::vector<v1::CurvePoint> points = Watch(trainer.get(), id, 0, &final_job);
  ASSERT_THAT(points, SizeIs(15));
  for (int i = 0; i < 15; ++i) EXPECT_EQ(points[i].cycle(), i + 1);
  EXPECT_EQ(final_job.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(final_job.cycles(), 15);
  EXPECT_FALSE(final_job.model_id().empty());
  EXPECT_EQ(final_job.request().preset(), "en1v4");
  EXPECT_EQ(final_job.display_name(), "small");
  EXPECT_EQ(final_job.stop_reason(), v1::STOP_REASON_MAX_CYCLES);

  // A late watcher from cycle 10 gets the replay of 10..15 only.
  v1::Job again;
  std::vector<v1::CurvePoint> tail = Watch(trainer.get(), id, 10, &again);
  ASSERT_THAT(tail, SizeIs(6));
  EXPECT_EQ(tail.front().cycle(), 10);
  EXPECT_EQ(again.state(), v1::JOB_STATE_SUCCEEDED);

  const v1::Job got = GetJob(trainer.get(), id);
  EXPECT_EQ(got.model_id(), final_job.model_id());
  EXPECT_TRUE(got.has_create_time());
  EXPECT_TRUE(got.has_end_time());
}

TEST_F(TestServerTest, ListJobsNewestFirstWithPagesAndStateFilter) {
  auto trainer = server_.trainer();
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i)
    ids.push_back(StartJob(trainer.get(), SmallJob(3, i + 1)));
  for (const std::string& id : ids)
    WaitForState(trainer.get(), id, v1::JOB_STATE_SUCCEEDED);

  v1::ListJobsRequest request;
  request.set_page_size(2);
  v1::ListJobsResponse first;
  {
    grpc::ClientContext context;
    ASSERT_THAT(Rpc(trainer->ListJobs(&context, request, &first)), IsOk());
  }
  ASSERT_THAT(first.jobs(), SizeIs(2));
  EXPECT_EQ(first.jobs(0).id(), ids[2]);
  EXPECT_EQ(first.jobs(1).id(), ids[1]);
  ASSERT_FALSE(first.next_page_token().empty());
  request.set_page_token(first.next_page_token());
  v1::ListJobsResponse second;
  {
    grpc::ClientContext context;
    ASSERT_THAT(Rpc(trainer->ListJobs(&context, request, &second)), IsOk());
  }
  ASSERT_THAT(second.jobs(), SizeIs(1));
  EXPECT_EQ(second.jobs(0).id(), ids[0]);
  EXPECT_TRUE(second.next_page_token().empty());

  v1::ListJobsRequest running;
  running.set_state(v1::JOB_STATE_RUNNING);
  v1::ListJobsResponse none;
  {
    grpc::ClientContext context;
    ASSERT_THAT(Rpc(trainer->ListJobs(&context, running, &none)), IsOk());
  }
  EXPECT_THAT(none.jobs(), SizeIs(0));

  v1::ListJobsRequest bad;
  bad.set_page_token("not-a-token");
  grpc::ClientContext context;
  EXPECT_THAT(
      Rpc(trainer->ListJobs(&context, bad, &none)),
      StatusIs(absl::StatusCode::kInvalidArgument, StartsWith("page_token")));
  grpc::ClientContext context2;
  bad.Clear();
  bad.set_page_size(-1);
  EXPECT_THAT(
      Rpc(trainer->ListJobs(&context2, bad, &none)),
      StatusIs(absl::StatusCode::kInvalidArgument, StartsWith("page_size")));
}

TEST_F(TestServerTest, StopRunningJobThenDelete) {
  auto trainer = server_.trainer();
  const std::string id = StartJob(trainer.get(), SmallJob(100000000));
  WaitForState(trainer.get(), id, v1::JOB_STATE_RUNNING);
  {
    grpc::ClientContext context;
    v1::DeleteJobRequest request;
    request.set_job_id(id);
    v1::DeleteJobResponse response;
    EXPECT_THAT(
        Rpc(trainer->DeleteJob(&context, request, &response)),
        StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("RUNNING")));
  }
  {
    grpc::ClientContext context;
    v1::StopJobRequest request;
    request.set_job_id(id);
    v1::Job job;
    ASSERT_THAT(Rpc(trainer->StopJob(&context, request, &job)), IsOk());
  }
  const v1::Job stopped =
      WaitForState(trainer.get(), id, v1::JOB_STATE_STOPPED);
  EXPECT_EQ(stopped.stop_reason(), v1::STOP_REASON_STOP_REQUESTED);
  EXPECT_FALSE(stopped.model_id().empty());
  {
    grpc::ClientContext context;
    v1::DeleteJobRequest request;
    request.set_job_id(id);
    v1::DeleteJobResponse response;
    EXPECT_THAT(Rpc(trainer->DeleteJob(&context, request, &response)), IsOk());
  }
  grpc::ClientContext context;
  v1::GetJobRequest request;
  request.set_job_id(id);
  v1::Job job;
  EXPECT_THAT(Rpc(trainer->GetJob(&context, request, &job)),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_F(TestServerTest, TrainerErrors) {
  auto trainer = server_.trainer();
  {
    v1::StartJobRequest request = SmallJob(5);
    request.mutable_options()->set_hidden_units(0);
    grpc::ClientContext context;
    v1::StartJobResponse response;
    EXPECT_THAT(Rpc(trainer->StartJob(&context, request, &response)),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         "options.hidden_units: must be in [1, 4096], got 0"));
  }
  {
    v1::StartJobRequest request = SmallJob(5);
    request.mutable_options()->set_learning_rate_output(std::nan(""));
    grpc::ClientContext context;
    v1::StartJobResponse response;
    EXPECT_THAT(Rpc(trainer->StartJob(&context, request, &response)),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         StartsWith("options.learning_rate_output")));
  }
  {
    grpc::ClientContext context;
    v1::GetJobRequest request;
    request.set_job_id("job-nope");
    v1::Job job;
    EXPECT_THAT(Rpc(trainer->GetJob(&context, request, &job)),
                StatusIs(absl::StatusCode::kNotFound));
  }
  {
    grpc::ClientContext context;
    v1::GetJobRequest request;
    v1::Job job;
    EXPECT_THAT(
        Rpc(trainer->GetJob(&context, request, &job)),
        StatusIs(absl::StatusCode::kInvalidArgument, StartsWith("job_id")));
  }
  {
    grpc::ClientContext context;
    v1::StopJobRequest request;
    request.set_job_id("job-nope");
    v1::Job job;
    EXPECT_THAT(Rpc(trainer->StopJob(&context, request, &job)),
                StatusIs(absl::StatusCode::kNotFound));
  }
  {
    grpc::ClientContext context;
    v1::DeleteJobRequest request;
    request.set_job_id("job-nope");
    v1::DeleteJobResponse response;
    EXPECT_THAT(Rpc(trainer->DeleteJob(&context, request, &response)),
                StatusIs(absl::StatusCode::kNotFound));
  }
  {
    grpc::ClientContext context;
    v1::WatchJobRequest request;
    request.set_job_id("job-nope");
    auto reader = trainer->WatchJob(&context, request);
    v1::WatchJobResponse message;
    EXPECT_FALSE(reader->Read(&message));
    EXPECT_THAT(Rpc(reader->Finish()), StatusIs(absl::StatusCode::kNotFound));
  }
}

TEST(TestServerQueueTest, FullQueueIsResourceExhausted) {
  server::Server::Options options = TestServer::DefaultOptions();
  options.max_queued_jobs = 0;
  TestServer server(options);
  auto trainer = server.trainer();
  grpc::ClientContext context;
  v1::StartJobResponse response;
  EXPECT_THAT(Rpc(trainer->StartJob(&context, SmallJob(5), &response)),
              StatusIs(absl::StatusCode::kResourceExhausted));
}

TEST_F(TestServerTest, WatcherCancelledMidStreamDoesNotBlockTraining) {
  auto trainer = server_.trainer();
  const std::string id = StartJob(trainer.get(), SmallJob(100000000));
  {
    grpc::ClientContext context;
    v1::WatchJobRequest request;
    request.set_job_id(id);
    auto reader = trainer->WatchJob(&context, request);
    v1::WatchJobResponse message;
    ASSERT_TRUE(reader->Read(&message));
    context.TryCancel();
    while (reader->Read(&message)) {
    }
    EXPECT_THAT(Rpc(reader->Finish()), StatusIs(absl::StatusCode::kCancelled));
  }
  const int64_t before = GetJob(trainer.get(), id).cycles();
  const absl::Time deadline = absl::Now() + absl::Seconds(30);
  while (GetJob(trainer.get(), id).cycles() <= before &&
         absl::Now() < deadline) {
    absl::SleepFor(absl::Milliseconds(10));
  }
  EXPECT_GT(GetJob(trainer.get(), id).cycles(), before);
  grpc::ClientContext context;
  v1::StopJobRequest request;
  request.set_job_id(id);
  v1::Job job;
  ASSERT_THAT(Rpc(trainer->StopJob(&context, request, &job)), IsOk());
  WaitForState(trainer.get(), id, v1::JOB_STATE_STOPPED);
}

class EmulatorsTest : public TestServerTest {
 protected:
  void SetUp() override {
    auto trainer = server_.trainer();
    const std::string id = StartJob(trainer.get(), SmallJob(10));
    model_id_ =
        WaitForState(trainer.get(), id, v1::JOB_STATE_SUCCEEDED).model_id();
    ASSERT_FALSE(model_id_.empty());
  }

  v1::QueryRequest Rows(int rows, int width) {
    v1::QueryRequest request;
    request.set_model_id(model_id_);
    for (int r = 0; r < rows; ++r) {
      v1::Row* row = request.add_inputs();
      for (int c = 0; c < width; ++c) row->add_values(0.5 + 0.25 * r + 0.1 * c);
    }
    return request;
  }

  std::string model_id_;
};

TEST_F(EmulatorsTest, ListGetQueryWithJacobian) {
  auto emulators = server_.emulators();
  {
    grpc::ClientContext context;
    v1::ListModelsResponse response;
    ASSERT_THAT(Rpc(emulators->ListModels(&context, v1::ListModelsRequest(),
                                          &response)),
                IsOk());
    ASSERT_THAT(response.models(), SizeIs(1));
    EXPECT_EQ(response.models(0).id(), model_id_);
  }
  v1::Model model;
  {
    grpc::ClientContext context;
    v1::GetModelRequest request;
    request.set_model_id(model_id_);
    ASSERT_THAT(Rpc(emulators->GetModel(&context, request, &model)), IsOk());
  }
  EXPECT_EQ(model.kind(), v1::EMULATOR_KIND_SENSORS);
  EXPECT_EQ(model.num_inputs(), 3);
  EXPECT_EQ(model.hidden_units(), 4);
  EXPECT_EQ(model.num_outputs(), 34);
  EXPECT_EQ(model.hidden_layers(), 1);
  EXPECT_EQ(model.network_inputs(), 3);
  EXPECT_EQ(model.network_outputs(), 34);
  EXPECT_EQ(model.encoding().form(), v1::EMULATOR_FORM_WHOLE_VEHICLE);
  EXPECT_EQ(model.preset(), "en1v4");
  EXPECT_EQ(model.algorithm(), v1::ALGORITHM_BATCH);
  EXPECT_EQ(model.cycles(), 10);
  EXPECT_THAT(model.test_rms_pct_per_output(), SizeIs(34));
  EXPECT_EQ(model.environment(), "straight");
  EXPECT_THAT(model.input_names(), ElementsAre("x", "y", "theta"));
  EXPECT_GT(model.train_rms_pct(), 0.0);

  grpc::ClientContext context;
  v1::QueryRequest request = Rows(3, 3);
  request.set_want_jacobian(true);
  v1::QueryResponse response;
  ASSERT_THAT(Rpc(emulators->Query(&context, request, &response)), IsOk());
  ASSERT_THAT(response.outputs(), SizeIs(3));
  EXPECT_THAT(response.outputs(0).values(), SizeIs(34));
  ASSERT_THAT(response.jacobians(), SizeIs(3));
  EXPECT_THAT(response.jacobians(0).values(), SizeIs(34 * 3));
  // The en1 readings don't depend on x; a network's do only weakly, but
  // every entry is finite.
  for (double v : response.jacobians(2).values()) EXPECT_TRUE(std::isfinite(v));
}

// GetModel and ListModels describe the network that was trained: a shared
// per-sensor network of two layers has 4 features (x, y and the beam's cos
// and sin) and 1 output, while the model is still queried with 3 inputs for
// 34 readings.
TEST_F(TestServerTest, ModelsDescribeDeepPerSensorNetworks) {
  auto trainer = server_.trainer();
  v1::StartJobRequest request = SmallJob(5);
  request.mutable_options()->set_algorithm(v1::ALGORITHM_ADAM);
  request.mutable_options()->set_hidden_layers(2);
  v1::EmulatorEncoding* encoding =
      request.mutable_options()->mutable_encoding();
  encoding->set_form(v1::EMULATOR_FORM_PER_SENSOR);
  encoding->set_heading_cos_sin(true);
  const std::string id = StartJob(trainer.get(), request);
  const std::string model_id =
      WaitForState(trainer.get(), id, v1::JOB_STATE_SUCCEEDED).model_id();
  ASSERT_FALSE(model_id.empty());
  auto emulators = server_.emulators();
  v1::Model model;
  {
    grpc::ClientContext context;
    v1::GetModelRequest get;
    get.set_model_id(model_id);
    ASSERT_THAT(Rpc(emulators->GetModel(&context, get, &model)), IsOk());
  }
  grpc::ClientContext context;
  v1::ListModelsResponse list;
  ASSERT_THAT(Rpc(emulators->ListModels(&context, v1::ListModelsRequest(),
                                        &list)),
              IsOk());
  ASSERT_THAT(list.models(), SizeIs(1));
  for (const v1::Model& m : {model, list.models(0)}) {
    EXPECT_EQ(m.num_inputs(), 3);
    EXPECT_EQ(m.num_outputs(), 34);
    EXPECT_EQ(m.hidden_units(), 4);
    EXPECT_EQ(m.hidden_layers(), 2);
    EXPECT_EQ(m.network_inputs(), 4);
    EXPECT_EQ(m.network_outputs(), 1);
    EXPECT_EQ(m.encoding().form(), v1::EMULATOR_FORM_PER_SENSOR);
    EXPECT_TRUE(m.encoding().heading_cos_sin());
    EXPECT_FALSE(m.encoding().relative_obstacles());
  }
}

TEST_F(EmulatorsTest, QueryErrors) {
  auto emulators = server_.emulators();
  {
    grpc::ClientContext context;
    v1::QueryRequest request = Rows(3, 3);
    request.mutable_inputs(1)->add_values(1.0);
    v1::QueryResponse response;
    EXPECT_THAT(Rpc(emulators->Query(&context, request, &response)),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         "inputs[1]: must have 3 values, got 4"));
  }
  {
    grpc::ClientContext context;
    v1::QueryRequest request = Rows(2, 3);
    request.mutable_inputs(1)->set_values(0, std::nan(""));
    v1::QueryResponse response;
    EXPECT_THAT(Rpc(emulators->Query(&context, request, &response)),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         StartsWith("inputs[1].values[0]")));
  }
  {
    grpc::ClientContext context;
    v1::QueryRequest request = Rows(1, 3);
    request.set_model_id("model-nope");
    v1::QueryResponse response;
    EXPECT_THAT(Rpc(emulators->Query(&context, request, &response)),
                StatusIs(absl::StatusCode::kNotFound));
  }
  {
    grpc::ClientContext context;
    v1::GetModelRequest request;
    request.set_model_id("model-nope");
    v1::Model model;
    EXPECT_THAT(Rpc(emulators->GetModel(&context, request, &model)),
                StatusIs(absl::StatusCode::kNotFound));
  }
}

TEST_F(EmulatorsTest, ExportImportRoundTripsBitExactlyThenDelete) {
  auto emulators = server_.emulators();
  v1::ExportModelResponse exported;
  {
    grpc::ClientContext context;
    v1::ExportModelRequest request;
    request.set_model_id(model_id_);
    ASSERT_THAT(Rpc(emulators->ExportModel(&context, request, &exported)),
                IsOk());
  }
  EXPECT_THAT(exported.serialized(), StartsWith("roboemu-emulator 4"));
  EXPECT_EQ(exported.model().id(), model_id_);
  v1::Model imported;
  {
    grpc::ClientContext context;
    v1::ImportModelRequest request;
    request.set_serialized(exported.serialized());
    request.set_display_name("copy");
    ASSERT_THAT(Rpc(emulators->ImportModel(&context, request, &imported)),
                IsOk());
  }
  EXPECT_NE(imported.id(), model_id_);
  EXPECT_EQ(imported.display_name(), "copy");
  EXPECT_EQ(imported.num_outputs(), 34);

  v1::QueryResponse original, copy;
  {
    grpc::ClientContext context;
    ASSERT_THAT(Rpc(emulators->Query(&context, Rows(4, 3), &original)), IsOk());
  }
  {
    grpc::ClientContext context;
    v1::QueryRequest request = Rows(4, 3);
    request.set_model_id(imported.id());
    ASSERT_THAT(Rpc(emulators->Query(&context, request, &copy)), IsOk());
  }
  ASSERT_EQ(original.outputs_size(), copy.outputs_size());
  for (int r = 0; r < original.outputs_size(); ++r) {
    for (int c = 0; c < 34; ++c) {
      EXPECT_EQ(original.outputs(r).values(c), copy.outputs(r).values(c));
    }
  }
  {
    grpc::ClientContext context;
    v1::ImportModelRequest request;
    request.set_serialized("roboemu-emulator 1\nthis is garbage\n");
    v1::Model model;
    EXPECT_THAT(Rpc(emulators->ImportModel(&context, request, &model)),
                StatusIs(absl::StatusCode::kDataLoss));
  }
  {
    grpc::ClientContext context;
    v1::ImportModelRequest request;
    v1::Model model;
    EXPECT_THAT(Rpc(emulators->ImportModel(&context, request, &model)),
                StatusIs(absl::StatusCode::kInvalidArgument));
  }
  {
    grpc::ClientContext context;
    v1::DeleteModelRequest request;
    request.set_model_id(imported.id());
    v1::DeleteModelResponse response;
    ASSERT_THAT(Rpc(emulators->DeleteModel(&context, request, &response)),
                IsOk());
  }
  {
    grpc::ClientContext context;
    v1::DeleteModelRequest request;
    request.set_model_id(imported.id());
    v1::DeleteModelResponse response;
    EXPECT_THAT(Rpc(emulators->DeleteModel(&context, request, &response)),
                StatusIs(absl::StatusCode::kNotFound));
  }
  {
    grpc::ClientContext context;
    v1::QueryRequest request = Rows(1, 3);
    request.set_model_id(imported.id());
    v1::QueryResponse response;
    EXPECT_THAT(Rpc(emulators->Query(&context, request, &response)),
                StatusIs(absl::StatusCode::kNotFound));
  }
  {
    grpc::ClientContext context;
    v1::ExportModelRequest request;
    request.set_model_id(imported.id());
    v1::ExportModelResponse response;
    EXPECT_THAT(Rpc(emulators->ExportModel(&context, request, &response)),
                StatusIs(absl::StatusCode::kNotFound));
  }
}

// The exported text carries the model's metadata: importing it restores
// what training alone knows (preset, algorithm, rms_pct figures, cycles,
// wall time, display name), and the copy exports the same text.
TEST_F(EmulatorsTest, ImportRestoresTheExportedMetadata) {
  auto emulators = server_.emulators();
  auto export_model = [&](const std::string& id) {
    grpc::ClientContext context;
    v1::ExportModelRequest request;
    request.set_model_id(id);
    v1::ExportModelResponse response;
    EXPECT_THAT(Rpc(emulators->ExportModel(&context, request, &response)),
                IsOk());
    return response;
  };
  const v1::ExportModelResponse exported = export_model(model_id_);
  const v1::Model& original = exported.model();
  ASSERT_EQ(original.preset(), "en1v4");
  ASSERT_GT(original.train_rms_pct(), 0.0);
  ASSERT_EQ(original.cycles(), 10);
  v1::Model imported;
  {
    grpc::ClientContext context;
    v1::ImportModelRequest request;
    request.set_serialized(exported.serialized());
    ASSERT_THAT(Rpc(emulators->ImportModel(&context, request, &imported)),
                IsOk());
  }
  v1::Model got;
  {
    grpc::ClientContext context;
    v1::GetModelRequest request;
    request.set_model_id(imported.id());
    ASSERT_THAT(Rpc(emulators->GetModel(&context, request, &got)), IsOk());
  }
  for (const v1::Model& m : {imported, got}) {
    EXPECT_NE(m.id(), original.id());
    EXPECT_EQ(m.job_id(), "");
    EXPECT_EQ(m.display_name(), "small");
    EXPECT_EQ(m.preset(), "en1v4");
    EXPECT_EQ(m.algorithm(), original.algorithm());
    EXPECT_EQ(m.train_rms_pct(), original.train_rms_pct());
    EXPECT_EQ(m.test_rms_pct(), original.test_rms_pct());
    EXPECT_THAT(m.test_rms_pct_per_output(),
                ElementsAreArray(original.test_rms_pct_per_output()));
    EXPECT_EQ(m.cycles(), 10);
    EXPECT_EQ(m.wall_seconds(), original.wall_seconds());
    EXPECT_EQ(m.spec().SerializeAsString(), original.spec().SerializeAsString());
    EXPECT_EQ(m.hidden_units(), original.hidden_units());
  }
  EXPECT_EQ(export_model(imported.id()).serialized(), exported.serialized());
}

// A text whose metadata is not a Model in JSON is refused, naming the block.
TEST_F(EmulatorsTest, ImportRejectsCorruptMetadataJson) {
  auto emulators = server_.emulators();
  v1::ExportModelResponse exported;
  {
    grpc::ClientContext context;
    v1::ExportModelRequest request;
    request.set_model_id(model_id_);
    ASSERT_THAT(Rpc(emulators->ExportModel(&context, request, &exported)),
                IsOk());
  }
  auto emulator = TrainedEmulator::Parse(exported.serialized());
  ASSERT_THAT(emulator, IsOk());
  for (const char* bad : {"{\"preset\": \"en1v4\"", "[1, 2]",
                          "{\"trainRmsPct\": \"high\"}"}) {
    grpc::ClientContext context;
    v1::ImportModelRequest request;
    request.set_serialized((*emulator)->WithMetadata(bad).value()->Serialize());
    v1::Model model;
    EXPECT_THAT(Rpc(emulators->ImportModel(&context, request, &model)),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         StartsWith("serialized.metadata: ")))
        << bad;
  }
}

TEST_F(TestServerTest, DescribeVehicleFollowsTheSpecLayout) {
  auto simulator = server_.simulator();
  grpc::ClientContext context;
  v1::DescribeVehicleResponse response;
  ASSERT_THAT(Rpc(simulator->DescribeVehicle(
                  &context, v1::DescribeVehicleRequest(), &response)),
              IsOk());
  ASSERT_THAT(response.sensors(), SizeIs(34));
  EXPECT_EQ(response.vehicle().width(), 1.0);
  // docs/model.md §2: sensor 0 at u = -2 + sep/2 with sep = 2.5/12, v = -W/2, beam
  // (0,-1).
  const v1::Sensor& s0 = response.sensors(0);
  EXPECT_EQ(s0.face(), v1::FACE_RIGHT);
  EXPECT_NEAR(s0.position().x(), -2.0 + 0.5 * 2.5 / 12.0, 1e-12);
  EXPECT_NEAR(s0.position().y(), -0.5, 1e-12);
  EXPECT_NEAR(s0.direction().y(), -1.0, 1e-12);
  // Sensor 24: first front sensor, at u = 0.5, v = -W/2 + W/10.
  const v1::Sensor& s24 = response.sensors(24);
  EXPECT_EQ(s24.face(), v1::FACE_FRONT);
  EXPECT_EQ(s24.index_on_face(), 0);
  EXPECT_NEAR(s24.position().x(), 0.5, 1e-12);
  EXPECT_NEAR(s24.position().y(), -0.4, 1e-12);

  grpc::ClientContext bad_context;
  v1::DescribeVehicleRequest bad;
  bad.mutable_vehicle()->set_width(-1);
  EXPECT_THAT(Rpc(simulator->DescribeVehicle(&bad_context, bad, &response)),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("vehicle.width")));
}

TEST_F(TestServerTest, SimulateSensorsMatchesSeedEquation23) {
  auto simulator = server_.simulator();
  v1::SimulateSensorsRequest request;
  v1::Scene* scene = request.add_scenes();
  scene->mutable_pose()->set_x(1.0);
  scene->mutable_pose()->set_y(2.0);
  grpc::ClientContext context;
  v1::SimulateSensorsResponse response;
  ASSERT_THAT(Rpc(simulator->SimulateSensors(&context, request, &response)),
              IsOk());
  ASSERT_THAT(response.readings(), SizeIs(1));
  ASSERT_THAT(response.readings(0).values(), SizeIs(34));
  // theta = 0: d = (y - WT) - W/2 = 2 - 0.5 - 0.5 = 1 for every right sensor.
  for (int i = 0; i < 12; ++i)
    EXPECT_NEAR(response.readings(0).values(i), 1.0, 1e-12);
  // Left sensors look away from the wall: nothing within R = 3.
  for (int i = 12; i < 24; ++i) EXPECT_EQ(response.readings(0).values(i), 3.0);

  v1::SimulateSensorsRequest bad = request;
  bad.mutable_scenes(0)->add_obstacles()->set_x(std::nan(""));
  grpc::ClientContext bad_context;
  EXPECT_THAT(Rpc(simulator->SimulateSensors(&bad_context, bad, &response)),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("scenes[0].obstacles[0].x")));
  bad = request;
  bad.mutable_environment()->set_name("maze");
  grpc::ClientContext bad_context2;
  EXPECT_THAT(Rpc(simulator->SimulateSensors(&bad_context2, bad, &response)),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("environment.name")));
}

TEST_F(TestServerTest, SimulateDynamicsAndRollout) {
  auto simulator = server_.simulator();
  v1::SimulateDynamicsRequest request;
  v1::Control* stop = request.add_controls();
  stop->set_go(0);
  stop->set_turn(1);
  v1::Control* straight = request.add_controls();
  straight->set_go(1);
  straight->set_turn(1);
  grpc::ClientContext context;
  v1::SimulateDynamicsResponse response;
  ASSERT_THAT(Rpc(simulator->SimulateDynamics(&context, request, &response)),
              IsOk());
  ASSERT_THAT(response.movements(), SizeIs(2));
  EXPECT_EQ(response.movements(0).forward(), 0.0);
  EXPECT_EQ(response.movements(1).forward(), 0.25);  // docs/model.md §5: (s, 0, 0)
  EXPECT_EQ(response.movements(1).dtheta(), 0.0);

  request.mutable_controls(0)->set_go(2);
  grpc::ClientContext bad_context;
  EXPECT_THAT(
      Rpc(simulator->SimulateDynamics(&bad_context, request, &response)),
      StatusIs(absl::StatusCode::kInvalidArgument,
               "controls[0].go: must be 0 or 1, got 2"));

  v1::RolloutRequest rollout;
  for (int i = 0; i < 4; ++i) {
    v1::Control* c = rollout.add_controls();
    c->set_go(1);
    c->set_turn(-1);
  }
  rollout.mutable_start()->set_y(2.0);
  rollout.mutable_environment();  // the straight wall
  v1::RolloutResponse poses;
  grpc::ClientContext rollout_context;
  ASSERT_THAT(Rpc(simulator->Rollout(&rollout_context, rollout, &poses)),
              IsOk());
  ASSERT_THAT(poses.poses(), SizeIs(5));
  EXPECT_NEAR(poses.poses(4).x(), 1.0, 1e-12);
  EXPECT_NEAR(poses.poses(4).y(), 2.0, 1e-12);
  ASSERT_THAT(poses.readings(), SizeIs(5));
  EXPECT_NEAR(poses.readings(4).values(0), 1.0, 1e-12);

  rollout.mutable_dynamics()->set_dist_per_interval(-1.0);
  grpc::ClientContext bad_rollout;
  EXPECT_THAT(Rpc(simulator->Rollout(&bad_rollout, rollout, &poses)),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("dynamics.dist_per_interval")));
}

TEST_F(TestServerTest, HealthServiceReportsServing) {
  grpc::GenericStub stub(server_.channel());
  grpc::ClientContext context;
  grpc::ByteBuffer request, response;
  grpc::Slice empty("");
  request = grpc::ByteBuffer(&empty, 1);
  absl::Notification done;
  grpc::Status status;
  stub.UnaryCall(&context, "/grpc.health.v1.Health/Check", grpc::StubOptions(),
                 &request, &response, [&](grpc::Status s) {
                   status = std::move(s);
                   done.Notify();
                 });
  done.WaitForNotification();
  ASSERT_THAT(Rpc(status), IsOk());
  std::vector<grpc::Slice> slices;
  ASSERT_TRUE(response.Dump(&slices).ok());
  std::string bytes;
  for (const grpc::Slice& s : slices) {
    bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  }
  // HealthCheckResponse{status: SERVING (1)}: field 1, varint 1.
  EXPECT_EQ(bytes, std::string("\x08\x01", 2));
}

TEST_F(EmulatorsTest, ConcurrentClientsGetConsistentAnswers) {
  auto emulators = server_.emulators();
  v1::QueryResponse expected;
  {
    grpc::ClientContext context;
    ASSERT_THAT(Rpc(emulators->Query(&context, Rows(5, 3), &expected)), IsOk());
  }
  std::vector<std::thread> threads;
  std::vector<int> failures(8, 0);
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      auto emulators = server_.emulators();
      auto simulator = server_.simulator();
      auto trainer = server_.trainer();
      for (int i = 0; i < 10; ++i) {
        grpc::ClientContext qc;
        v1::QueryResponse got;
        if (!emulators->Query(&qc, Rows(5, 3), &got).ok() ||
            got.outputs(4).values(33) != expected.outputs(4).values(33)) {
          ++failures[t];
        }
        grpc::ClientContext sc;
        v1::DescribeVehicleResponse vehicle;
        if (!simulator
                 ->DescribeVehicle(&sc, v1::DescribeVehicleRequest(), &vehicle)
                 .ok() ||
            vehicle.sensors_size() != 34) {
          ++failures[t];
        }
        grpc::ClientContext lc;
        v1::ListJobsResponse jobs;
        if (!trainer->ListJobs(&lc, v1::ListJobsRequest(), &jobs).ok() ||
            jobs.jobs_size() != 1) {
          ++failures[t];
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < 8; ++t) EXPECT_EQ(failures[t], 0) << "client " << t;
}

void DeleteJob(v1::Trainer::Stub* stub, const std::string& id) {
  grpc::ClientContext context;
  v1::DeleteJobRequest request;
  request.set_job_id(id);
  v1::DeleteJobResponse response;
  EXPECT_THAT(Rpc(stub->DeleteJob(&context, request, &response)), IsOk());
}

v1::ServerStatusResponse ServerStatus(v1::Trainer::Stub* stub) {
  grpc::ClientContext context;
  v1::ServerStatusResponse response;
  EXPECT_THAT(Rpc(stub->ServerStatus(&context, v1::ServerStatusRequest(),
                                     &response)),
              IsOk());
  return response;
}

TEST(ServerLimitsTest, StoredJobsLimitIsResourceExhaustedUntilADelete) {
  server::Server::Options options = TestServer::DefaultOptions();
  options.max_stored_jobs = 2;
  TestServer server(options);
  auto trainer = server.trainer();
  const std::string first = StartJob(trainer.get(), SmallJob(3, 1));
  const std::string second = StartJob(trainer.get(), SmallJob(3, 2));
  WaitForState(trainer.get(), first, v1::JOB_STATE_SUCCEEDED);
  WaitForState(trainer.get(), second, v1::JOB_STATE_SUCCEEDED);
  {
    grpc::ClientContext context;
    v1::StartJobResponse response;
    EXPECT_THAT(
        Rpc(trainer->StartJob(&context, SmallJob(3, 3), &response)),
        StatusIs(absl::StatusCode::kResourceExhausted,
                 HasSubstr("max_stored_jobs (2)")));
  }
  DeleteJob(trainer.get(), first);
  const std::string third = StartJob(trainer.get(), SmallJob(3, 3));
  EXPECT_EQ(WaitForState(trainer.get(), third, v1::JOB_STATE_SUCCEEDED).id(),
            third);
}

TEST(ServerLimitsTest, CurvePointsLimitRejectsFineReportsAtStartJob) {
  server::Server::Options options = TestServer::DefaultOptions();
  options.max_curve_points_per_job = 50;
  TestServer server(options);
  auto trainer = server.trainer();
  v1::StartJobRequest request = SmallJob(100);
  request.mutable_options()->set_report_every(1);  // 100 points
  {
    grpc::ClientContext context;
    v1::StartJobResponse response;
    EXPECT_THAT(Rpc(trainer->StartJob(&context, request, &response)),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         StartsWith("options.report_every")));
  }
  request.mutable_options()->set_report_every(2);  // 50 points: at the limit
  const std::string id = StartJob(trainer.get(), request);
  v1::Job final_job;
  const std::vector<v1::CurvePoint> points =
      Watch(trainer.get(), id, 0, &final_job);
  EXPECT_EQ(final_job.state(), v1::JOB_STATE_SUCCEEDED);
  ASSERT_THAT(points, SizeIs(50));
  EXPECT_EQ(points.back().cycle(), 100);
}

TEST(ServerStatusTest, ReportsPoolJobsAndStore) {
  server::Server::Options options = TestServer::DefaultOptions();
  options.pool_threads = 3;
  options.max_running_jobs = 1;
  TestServer server(options);
  auto trainer = server.trainer();
  const v1::ServerStatusResponse idle = ServerStatus(trainer.get());
  EXPECT_THAT(idle.version(), ::testing::MatchesRegex("[0-9]+\\.[0-9]+\\.[0-9]+"));
  EXPECT_EQ(idle.pool_threads(), 3);
  EXPECT_EQ(idle.max_running_jobs(), 1);
  EXPECT_EQ(idle.running_jobs(), 0);
  EXPECT_EQ(idle.queued_jobs(), 0);
  EXPECT_EQ(idle.stored_jobs(), 0);
  EXPECT_EQ(idle.cycles_per_second(), 0.0);
  EXPECT_GT(idle.store_bytes(), 0);  // the schema's pages

  const std::string running = StartJob(trainer.get(), SmallJob(100000000, 1));
  const std::string queued = StartJob(trainer.get(), SmallJob(100000000, 2));
  WaitForState(trainer.get(), running, v1::JOB_STATE_RUNNING);
  const absl::Time deadline = absl::Now() + absl::Seconds(60);
  while (GetJob(trainer.get(), running).cycles() == 0 &&
         absl::Now() < deadline) {
    absl::SleepFor(absl::Milliseconds(10));
  }
  const v1::ServerStatusResponse busy = ServerStatus(trainer.get());
  EXPECT_EQ(busy.running_jobs(), 1);
  EXPECT_EQ(busy.queued_jobs(), 1);
  EXPECT_EQ(busy.stored_jobs(), 2);
  EXPECT_GT(busy.cycles_per_second(), 0.0);
  EXPECT_GE(busy.pool_utilization(), 0.0);
  EXPECT_LE(busy.pool_utilization(), 1.0);
  EXPECT_GE(busy.uptime_seconds(), idle.uptime_seconds());
  // The window runs from the previous call, so it is within the uptime
  // between the two.
  EXPECT_LE(busy.utilization_window_seconds(),
            busy.uptime_seconds() - idle.uptime_seconds() + 1e-3);
  EXPECT_EQ(busy.start_time().seconds(), idle.start_time().seconds());
  for (const std::string& id : {queued, running}) {
    grpc::ClientContext context;
    v1::StopJobRequest request;
    request.set_job_id(id);
    v1::Job job;
    EXPECT_THAT(Rpc(trainer->StopJob(&context, request, &job)), IsOk());
  }
  WaitForState(trainer.get(), running, v1::JOB_STATE_STOPPED);
}

TEST(ServerResumeTest, ErrorsForUnknownAndUninterruptedJobs) {
  TestServer server;
  auto trainer = server.trainer();
  {
    grpc::ClientContext context;
    v1::ResumeJobRequest request;
    request.set_job_id("job-0000000000000000");
    v1::Job job;
    EXPECT_THAT(Rpc(trainer->ResumeJob(&context, request, &job)),
                StatusIs(absl::StatusCode::kNotFound));
  }
  const std::string id = StartJob(trainer.get(), SmallJob(3));
  WaitForState(trainer.get(), id, v1::JOB_STATE_SUCCEEDED);
  {
    grpc::ClientContext context;
    v1::ResumeJobRequest request;
    request.set_job_id(id);
    v1::Job job;
    EXPECT_THAT(Rpc(trainer->ResumeJob(&context, request, &job)),
                StatusIs(absl::StatusCode::kFailedPrecondition,
                         HasSubstr("only an INTERRUPTED job")));
  }
  {
    grpc::ClientContext context;
    v1::Job job;
    EXPECT_THAT(Rpc(trainer->ResumeJob(&context, v1::ResumeJobRequest(), &job)),
                StatusIs(absl::StatusCode::kInvalidArgument, "job_id: must not be empty"));
  }
}

}  // namespace
}  // namespace roboemu::testing

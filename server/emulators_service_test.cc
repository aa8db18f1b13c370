// The Emulators service through the in-process server, on a model trained
// by a small job: metadata, queries, export / import and each error code.
#include "server/emulators_service.h"

#include <cmath>
#include <string>

#include "core/emulator/emulator_spec.h"
#include "core/emulator/encoding.h"
#include "core/emulator/trained_emulator.h"
#include "core/nn/network.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/grpc_matchers.h"
#include "tests/testing/rpc_requests.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/test_server.h"
#include "tests/testing/trainer_calls.h"

namespace roboemu::testing {
namespace {

using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::SizeIs;
using ::testing::StartsWith;
using Stub = v1::Emulators::Stub;

class EmulatorsServiceTest : public ::testing::Test {
 protected:
  // The model of a 10-cycle SmallJob, trained at the first call.
  const std::string& model_id() {
    if (model_id_.empty()) {
      model_id_ = TrainModel(server_.trainer().get(), SmallJob(10));
    }
    return model_id_;
  }

  absl::StatusOr<v1::QueryResponse> Query(const v1::QueryRequest& request) {
    return CallRpc(*emulators_, &Stub::Query, request);
  }
  absl::StatusOr<v1::ExportModelResponse> Export(const std::string& id) {
    return CallRpc(*emulators_, &Stub::ExportModel,
                   WithModelId<v1::ExportModelRequest>(id));
  }
  absl::StatusOr<v1::Model> Import(const std::string& serialized,
                                   const std::string& display_name) {
    v1::ImportModelRequest request;
    request.set_serialized(serialized);
    request.set_display_name(display_name);
    return CallRpc(*emulators_, &Stub::ImportModel, request);
  }

  TestServer server_;
  std::unique_ptr<Stub> emulators_ = server_.emulators();
  std::string model_id_;
};

TEST_F(EmulatorsServiceTest, ListAndGetDescribeTheTrainedModel) {
  ASSERT_FALSE(model_id().empty());
  ROBOEMU_ASSERT_OK_AND_ASSIGN(
      v1::ListModelsResponse list,
      CallRpc(*emulators_, &Stub::ListModels, v1::ListModelsRequest()));
  ASSERT_THAT(list.models(), SizeIs(1));
  EXPECT_EQ(list.models(0).id(), model_id());
  ROBOEMU_ASSERT_OK_AND_ASSIGN(
      v1::Model model, CallRpc(*emulators_, &Stub::GetModel,
                               WithModelId<v1::GetModelRequest>(model_id())));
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
}

TEST_F(EmulatorsServiceTest, QueryAnswersEveryRowWithItsJacobian) {
  v1::QueryRequest request = QueryRows(model_id(), 3, 3);
  request.set_want_jacobian(true);
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::QueryResponse response, Query(request));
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
TEST_F(EmulatorsServiceTest, ModelsDescribeDeepPerSensorNetworks) {
  v1::StartJobRequest request = SmallJob(5);
  request.mutable_options()->set_algorithm(v1::ALGORITHM_ADAM);
  request.mutable_options()->set_hidden_layers(2);
  v1::EmulatorEncoding* encoding =
      request.mutable_options()->mutable_encoding();
  encoding->set_form(v1::EMULATOR_FORM_PER_SENSOR);
  encoding->set_heading_cos_sin(true);
  const std::string deep_id = TrainModel(server_.trainer().get(), request);
  ASSERT_FALSE(deep_id.empty());
  ROBOEMU_ASSERT_OK_AND_ASSIGN(
      v1::Model model, CallRpc(*emulators_, &Stub::GetModel,
                               WithModelId<v1::GetModelRequest>(deep_id)));
  ROBOEMU_ASSERT_OK_AND_ASSIGN(
      v1::ListModelsResponse list,
      CallRpc(*emulators_, &Stub::ListModels, v1::ListModelsRequest()));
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

TEST_F(EmulatorsServiceTest, QueryRowOfTheWrongWidthIsInvalidArgument) {
  v1::QueryRequest request = QueryRows(model_id(), 3, 3);
  request.mutable_inputs(1)->add_values(1.0);
  EXPECT_THAT(Query(request), StatusIs(absl::StatusCode::kInvalidArgument,
                                       "inputs[1]: must have 3 values, got 4"));
}

TEST_F(EmulatorsServiceTest, QueryWithANaNIsInvalidArgument) {
  v1::QueryRequest request = QueryRows(model_id(), 2, 3);
  request.mutable_inputs(1)->set_values(0, std::nan(""));
  EXPECT_THAT(Query(request), StatusIs(absl::StatusCode::kInvalidArgument,
                                       StartsWith("inputs[1].values[0]")));
}

TEST_F(EmulatorsServiceTest, QueryOfUnknownModelIsNotFound) {
  EXPECT_THAT(Query(QueryRows("model-nope", 1, 3)),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_F(EmulatorsServiceTest, GetModelOfUnknownIdIsNotFound) {
  EXPECT_THAT(CallRpc(*emulators_, &Stub::GetModel,
                      WithModelId<v1::GetModelRequest>("model-nope")),
              StatusIs(absl::StatusCode::kNotFound));
}

TEST_F(EmulatorsServiceTest, ExportThenImportAnswersBitExactly) {
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::ExportModelResponse exported,
                               Export(model_id()));
  EXPECT_THAT(exported.serialized(), StartsWith("roboemu-emulator 4"));
  EXPECT_EQ(exported.model().id(), model_id());
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::Model imported,
                               Import(exported.serialized(), "copy"));
  EXPECT_NE(imported.id(), model_id());
  EXPECT_EQ(imported.display_name(), "copy");
  EXPECT_EQ(imported.num_outputs(), 34);

  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::QueryResponse original,
                               Query(QueryRows(model_id(), 4, 3)));
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::QueryResponse copy,
                               Query(QueryRows(imported.id(), 4, 3)));
  ASSERT_EQ(original.outputs_size(), copy.outputs_size());
  for (int r = 0; r < original.outputs_size(); ++r) {
    for (int c = 0; c < 34; ++c) {
      EXPECT_EQ(original.outputs(r).values(c), copy.outputs(r).values(c));
    }
  }
}

// The exported text carries the model's metadata: importing it restores
// what training alone knows (preset, algorithm, rms_pct figures, cycles,
// wall time, display name), and the copy exports the same text.
TEST_F(EmulatorsServiceTest, ImportRestoresTheExportedMetadata) {
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::ExportModelResponse exported,
                               Export(model_id()));
  const v1::Model& original = exported.model();
  ASSERT_EQ(original.preset(), "en1v4");
  ASSERT_GT(original.train_rms_pct(), 0.0);
  ASSERT_EQ(original.cycles(), 10);
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::Model imported,
                               Import(exported.serialized(), ""));
  ROBOEMU_ASSERT_OK_AND_ASSIGN(
      v1::Model got, CallRpc(*emulators_, &Stub::GetModel,
                             WithModelId<v1::GetModelRequest>(imported.id())));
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
    EXPECT_EQ(m.spec().SerializeAsString(),
              original.spec().SerializeAsString());
    EXPECT_EQ(m.hidden_units(), original.hidden_units());
  }
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::ExportModelResponse again,
                               Export(imported.id()));
  EXPECT_EQ(again.serialized(), exported.serialized());
}

// A text whose metadata is not a Model in JSON is refused, naming the block.
TEST_F(EmulatorsServiceTest, ImportRejectsCorruptMetadataJson) {
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::ExportModelResponse exported,
                               Export(model_id()));
  auto emulator = TrainedEmulator::Parse(exported.serialized());
  ASSERT_THAT(emulator, IsOk());
  for (const char* bad :
       {"{\"preset\": \"en1v4\"", "[1, 2]", "{\"trainRmsPct\": \"high\"}"}) {
    EXPECT_THAT(Import((*emulator)->WithMetadata(bad).value()->Serialize(), ""),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         StartsWith("serialized.metadata: ")))
        << bad;
  }
}

TEST_F(EmulatorsServiceTest, ImportOfGarbageIsDataLoss) {
  EXPECT_THAT(Import("roboemu-emulator 1\nthis is garbage\n", ""),
              StatusIs(absl::StatusCode::kDataLoss));
}

TEST_F(EmulatorsServiceTest, ImportOfNothingIsInvalidArgument) {
  EXPECT_THAT(
      CallRpc(*emulators_, &Stub::ImportModel, v1::ImportModelRequest()),
      StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST_F(EmulatorsServiceTest, DeletedModelIsNotFoundEverywhere) {
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::ExportModelResponse exported,
                               Export(model_id()));
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::Model imported,
                               Import(exported.serialized(), ""));
  const auto remove = WithModelId<v1::DeleteModelRequest>(imported.id());
  ASSERT_THAT(CallRpc(*emulators_, &Stub::DeleteModel, remove), IsOk());
  EXPECT_THAT(CallRpc(*emulators_, &Stub::DeleteModel, remove),
              StatusIs(absl::StatusCode::kNotFound));
  EXPECT_THAT(Query(QueryRows(imported.id(), 1, 3)),
              StatusIs(absl::StatusCode::kNotFound));
  EXPECT_THAT(Export(imported.id()), StatusIs(absl::StatusCode::kNotFound));
}

// The model text of an en1 network whose emulator is called `name`.
std::string ModelTextNamed(const std::string& name) {
  EmulatorSpec spec = *StandardEmulatorSpec("en1");
  spec.name = name;
  NetworkWeights net;
  net.num_inputs = 3;
  net.hidden_units = 2;
  net.num_outputs = 34;
  net.weights = VectorXd::Constant(NumNetworkParameters(3, 2, 34, 1), 0.01);
  auto emulator = TrainedEmulator::Create(spec, EmulatorEncoding(), net);
  EXPECT_THAT(emulator, IsOk());
  return emulator.ok() ? (*emulator)->Serialize() : "";
}

TEST_F(EmulatorsServiceTest, ImportRejectsABadNameInTheModelText) {
  // (The text format itself refuses line breaks in names.)
  EXPECT_THAT(Import(ModelTextNamed("two\tcols"), ""),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "serialized.name: must be printable UTF-8, got U+0009 "
                       "at byte 3"));
  EXPECT_THAT(Import(ModelTextNamed(std::string(65, 'n')), ""),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "serialized.name: must be at most 64 bytes, got 65"));
  EXPECT_THAT(Import(ModelTextNamed("fine"), ""), IsOk());
}

TEST_F(EmulatorsServiceTest, ImportRejectsAHugeDisplayName) {
  EXPECT_THAT(Import(ModelTextNamed("en1"), std::string(300, 'd')),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "display_name: must be at most 256 bytes, got 300"));
}

TEST_F(EmulatorsServiceTest, OverlongModelIdIsInvalidArgument) {
  EXPECT_THAT(CallRpc(*emulators_, &Stub::GetModel,
                      WithModelId<v1::GetModelRequest>(std::string(65, 'm'))),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "model_id: must be at most 64 bytes, got 65"));
}

}  // namespace
}  // namespace roboemu::testing

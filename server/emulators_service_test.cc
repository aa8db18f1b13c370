// The Emulators service through the in-process server, on a model trained
// by a small job: metadata, queries, export / import and each error code.
#include "server/emulators_service.h"

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/base/casts.h"
#include "absl/strings/str_cat.h"
#include "core/controller/controller_model.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/encoding.h"
#include "core/emulator/test_emulators.h"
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
using ::testing::HasSubstr;
using ::testing::IsEmpty;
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

// The doubles of `values`, as bits: "the same answer" means bit for bit.
template <typename Values>
std::vector<uint64_t> Bits(const Values& values) {
  std::vector<uint64_t> bits;
  for (double v : values) bits.push_back(absl::bit_cast<uint64_t>(v));
  return bits;
}

// The values of every row, one after another.
std::vector<double> Flatten(
    const google::protobuf::RepeatedPtrField<v1::Row>& rows) {
  std::vector<double> values;
  for (const v1::Row& row : rows) {
    values.insert(values.end(), row.values().begin(), row.values().end());
  }
  return values;
}

TEST_F(EmulatorsServiceTest, PackedQueryAnswersTheNestedQuerysBits) {
  v1::QueryRequest nested = QueryRows(model_id(), 7, 3);
  nested.set_want_jacobian(true);
  v1::QueryRequest packed = PackedQuery(model_id(), 7, 3);
  packed.set_want_jacobian(true);
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::QueryResponse rows, Query(nested));
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::QueryResponse flat, Query(packed));
  // Each answer in the layout of its request.
  EXPECT_THAT(rows.packed_outputs(), IsEmpty());
  EXPECT_THAT(flat.outputs(), IsEmpty());
  EXPECT_THAT(flat.jacobians(), IsEmpty());
  ASSERT_THAT(flat.packed_outputs(), SizeIs(7 * 34));
  ASSERT_THAT(flat.packed_jacobians(), SizeIs(7 * 34 * 3));
  EXPECT_EQ(Bits(flat.packed_outputs()), Bits(Flatten(rows.outputs())));
  EXPECT_EQ(Bits(flat.packed_jacobians()), Bits(Flatten(rows.jacobians())));
}

// 3000 rows with Jacobians (1104 bytes a row at most): chunks of 949 rows,
// in order, each under 4 MB, together the unary answer's bits.
TEST_F(EmulatorsServiceTest, QueryStreamAnswersTheUnaryBitsInChunks) {
  v1::QueryRequest request = PackedQuery(model_id(), 3000, 3);
  request.set_want_jacobian(true);
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::QueryResponse unary, Query(request));
  grpc::ClientContext context;
  auto reader = emulators_->QueryStream(&context, request);
  v1::QueryChunk chunk;
  std::vector<double> outputs, jacobians;
  std::vector<int> sizes;
  while (reader->Read(&chunk)) {
    EXPECT_EQ(chunk.first_row(), static_cast<int>(outputs.size() / 34));
    EXPECT_LT(chunk.ByteSizeLong(), 4u << 20);
    EXPECT_EQ(chunk.packed_outputs_size(), chunk.row_count() * 34);
    EXPECT_EQ(chunk.packed_jacobians_size(), chunk.row_count() * 34 * 3);
    sizes.push_back(chunk.row_count());
    outputs.insert(outputs.end(), chunk.packed_outputs().begin(),
                   chunk.packed_outputs().end());
    jacobians.insert(jacobians.end(), chunk.packed_jacobians().begin(),
                     chunk.packed_jacobians().end());
  }
  EXPECT_THAT(Rpc(reader->Finish()), IsOk());
  EXPECT_THAT(sizes, ElementsAre(949, 949, 949, 153));
  EXPECT_EQ(Bits(outputs), Bits(unary.packed_outputs()));
  EXPECT_EQ(Bits(jacobians), Bits(unary.packed_jacobians()));
}

// A unary answer must fit a default client's 4 MB receive limit: with
// Jacobians (34 + 102 doubles and at most 16 bytes of framing a row) that
// is (4 MiB - 64 KiB) / 1104 = 3739 rows, in either layout.
TEST_F(EmulatorsServiceTest, QueryRefusesAnAnswerBeyondTheReceiveLimit) {
  v1::QueryRequest request = PackedQuery(model_id(), 3740, 3);
  request.set_want_jacobian(true);
  EXPECT_THAT(Query(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "row_count: the answer to 3740 rows would exceed 4 MB, "
                       "gRPC's default receive limit (at most 3739 rows a "
                       "call with Jacobians for this model): use "
                       "QueryStream"));
  for (v1::QueryRequest at_limit :
       {PackedQuery(model_id(), 3739, 3), QueryRows(model_id(), 3739, 3)}) {
    at_limit.set_want_jacobian(true);
    ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::QueryResponse answer, Query(at_limit));
    EXPECT_LT(answer.ByteSizeLong(), 4u << 20);
  }
  // Without Jacobians 3740 rows are 0.3 of that.
  request.set_want_jacobian(false);
  EXPECT_THAT(Query(request), IsOk());
}

TEST_F(EmulatorsServiceTest, PackedQueryErrorsNameTheField) {
  v1::QueryRequest request = PackedQuery(model_id(), 2, 3);
  request.mutable_packed()->RemoveLast();
  EXPECT_THAT(Query(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "packed: must hold row_count x 3 = 6 values, got 5"));
  request = PackedQuery(model_id(), 2, 3);
  request.set_packed(4, std::nan(""));
  EXPECT_THAT(Query(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("packed[4]: must be finite")));
  request = PackedQuery(model_id(), 0, 3);
  request.set_row_count(-1);
  EXPECT_THAT(Query(request), StatusIs(absl::StatusCode::kInvalidArgument,
                                       "row_count: must be >= 0, got -1"));
  request = PackedQuery(model_id(), 1, 3);
  *request.add_inputs() = QueryRows(model_id(), 1, 3).inputs(0);
  EXPECT_THAT(Query(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "inputs: set either packed and row_count or "
                       "(deprecated) inputs, not both"));
  grpc::ClientContext context;
  auto reader = emulators_->QueryStream(&context, QueryRows(model_id(), 1, 3));
  v1::QueryChunk chunk;
  EXPECT_FALSE(reader->Read(&chunk));
  EXPECT_THAT(Rpc(reader->Finish()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "inputs: QueryStream takes packed rows only (packed "
                       "and row_count)"));
}

TEST(EmulatorsServiceLimitsTest, MaxQueryRowsBoundsEveryLayout) {
  server::Server::Options options = TestServer::DefaultOptions();
  options.max_query_rows = 4;
  TestServer server(options);
  const std::string id = TrainModel(server.trainer().get(), SmallJob(3));
  auto emulators = server.emulators();
  const char* message = ": at most 4 rows (the server's max_query_rows), got 5";
  EXPECT_THAT(CallRpc(*emulators, &Stub::Query, QueryRows(id, 5, 3)),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       absl::StrCat("inputs", message)));
  EXPECT_THAT(CallRpc(*emulators, &Stub::Query, PackedQuery(id, 5, 3)),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       absl::StrCat("row_count", message)));
  grpc::ClientContext context;
  auto reader = emulators->QueryStream(&context, PackedQuery(id, 5, 3));
  v1::QueryChunk chunk;
  EXPECT_FALSE(reader->Read(&chunk));
  EXPECT_THAT(Rpc(reader->Finish()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       absl::StrCat("row_count", message)));
  EXPECT_THAT(CallRpc(*emulators, &Stub::Query, PackedQuery(id, 4, 3)), IsOk());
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

// A controller travels the same way: its own text, imported as a
// controller that steers to the same bits; a controller text with a task no
// one knows names the field; a corrupt one is DATA_LOSS.
TEST_F(EmulatorsServiceTest, ControllerExportThenImportSteersBitExactly) {
  const std::string controller =
      TrainModel(server_.trainer().get(), SmallControllerJob(3));
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::ExportModelResponse exported,
                               Export(controller));
  EXPECT_THAT(exported.serialized(), StartsWith("roboemu-controller 1\n"));
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::Model imported,
                               Import(exported.serialized(), "steer copy"));
  EXPECT_NE(imported.id(), controller);
  EXPECT_EQ(imported.kind(), v1::EMULATOR_KIND_CONTROLLER);
  EXPECT_EQ(imported.display_name(), "steer copy");
  EXPECT_EQ(imported.environment(), "straight");
  EXPECT_EQ(imported.num_inputs(), 36);
  EXPECT_THAT(imported.output_names(), ElementsAre("steer"));
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::ExportModelResponse again,
                               Export(imported.id()));
  EXPECT_EQ(again.serialized(), exported.serialized());

  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::QueryResponse original,
                               Query(QueryRows(controller, 5, 36)));
  ROBOEMU_ASSERT_OK_AND_ASSIGN(v1::QueryResponse copy,
                               Query(QueryRows(imported.id(), 5, 36)));
  ASSERT_EQ(original.outputs_size(), 5);
  ASSERT_EQ(copy.outputs_size(), 5);
  for (int r = 0; r < 5; ++r) {
    EXPECT_EQ(original.outputs(r).values(0), copy.outputs(r).values(0));
  }

  // A well-formed text whose task no one knows, and a corrupt one.
  ROBOEMU_ASSERT_OK_AND_ASSIGN(std::shared_ptr<const ControllerModel> parsed,
                               ControllerModel::Parse(exported.serialized()));
  ROBOEMU_ASSERT_OK_AND_ASSIGN(
      std::shared_ptr<const ControllerModel> swimmer,
      ControllerModel::Create("swim_laps", parsed->controller()));
  EXPECT_THAT(Import(swimmer->Serialize(), ""),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("serialized.task: ")));
  std::string corrupt = exported.serialized();
  corrupt.replace(corrupt.find("task follow_wall"), 16, "task pass_wall__");
  EXPECT_THAT(Import(corrupt, ""),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("checksum")));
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
  auto emulator = TrainedEmulator::Create(
      spec, EmulatorEncoding(),
      test_emulators::ConstantNetwork(3, 2, 34, 1, 0.01));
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

#include "server/emulators_service.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "api/grpc_status.h"
#include "api/query_conversions.h"
#include "api/text_fields.h"
#include "core/base/status_macros.h"
#include "core/controller/controller_model.h"
#include "core/emulator/emulator_spec.h"
#include "server/controller_queries.h"
#include "server/page_tokens.h"

namespace roboemu::server {
namespace {

absl::Status RequireId(absl::string_view id) {
  return api::CheckId(id, "model_id");
}

// The metadata block of an exported text (TrainedEmulator::metadata()):
// the stored v1.Model in protobuf's JSON mapping, without what only this
// server knows (id, job id, time of publication).
absl::StatusOr<std::string> MetadataToJson(v1::Model model) {
  model.clear_id();
  model.clear_job_id();
  model.clear_create_time();
  std::string json;
  const auto status = google::protobuf::util::MessageToJsonString(
      model, &json, google::protobuf::util::JsonPrintOptions());
  if (!status.ok()) {
    return absl::InternalError(
        absl::StrCat("metadata: ", status.message().ToString()));
  }
  return json;
}

// Returns the v1.Model of an exported text's metadata block; unknown fields
// (a newer server's) are ignored.
absl::StatusOr<v1::Model> MetadataFromJson(absl::string_view json) {
  v1::Model model;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = true;
  const auto status = google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(json.data(), json.size()), &model, options);
  if (!status.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("serialized.metadata: not a roboemu.v1.Model in JSON: ",
                     status.message().ToString()));
  }
  return model;
}

// InvalidArgument unless the metadata block of an imported text keeps the
// limits of what a client stores (api/text_fields.h): it is shown in every
// view of the model.
absl::Status CheckExportedMetadata(const v1::Model& exported,
                                   const TrainedEmulator& emulator) {
  RETURN_IF_ERROR(api::CheckTextFields(exported, "serialized.metadata"));
  const size_t outputs = OutputNames(emulator.spec()).size();
  if (static_cast<size_t>(exported.test_rms_pct_per_output_size()) > outputs) {
    return absl::InvalidArgumentError(
        absl::StrCat("serialized.metadata.test_rms_pct_per_output: at most ",
                     outputs, " values (one per output), got ",
                     exported.test_rms_pct_per_output_size()));
  }
  return absl::OkStatus();
}

// Copies into *model what training alone knows of a model (the rest follows
// from the emulator) from `exported`, the metadata it was exported with.
void RestoreTrainingFields(const v1::Model& exported, v1::Model* model) {
  if (model->display_name().empty()) {
    model->set_display_name(exported.display_name());
  }
  model->set_algorithm(exported.algorithm());
  model->set_preset(exported.preset());
  model->set_train_rms_pct(exported.train_rms_pct());
  model->set_test_rms_pct(exported.test_rms_pct());
  *model->mutable_test_rms_pct_per_output() =
      exported.test_rms_pct_per_output();
  model->set_cycles(exported.cycles());
  model->set_wall_seconds(exported.wall_seconds());
}

// Returns a model's metadata: the stored record's, with an imported
// model's training figures (preset, algorithm, rms_pct, cycles, ...) from
// the metadata block of its text.
absl::StatusOr<v1::Model> ModelView(ModelRegistry* registry,
                                    absl::string_view id) {
  ASSIGN_OR_RETURN(v1::Model model, registry->GetMetadata(id));
  // A controller's text carries no exported metadata to restore.
  if (!model.job_id().empty() || model.kind() == v1::EMULATOR_KIND_CONTROLLER) {
    return model;
  }
  ASSIGN_OR_RETURN(std::shared_ptr<const TrainedEmulator> emulator,
                   registry->Get(id));
  if (emulator->metadata().empty()) return model;
  ASSIGN_OR_RETURN(const v1::Model exported,
                   MetadataFromJson(emulator->metadata()));
  RestoreTrainingFields(exported, &model);
  return model;
}

}  // namespace

grpc::Status EmulatorsServiceImpl::ListModels(
    grpc::ServerContext*, const v1::ListModelsRequest* request,
    v1::ListModelsResponse* response) {
  absl::Status status = [&]() -> absl::Status {
    ASSIGN_OR_RETURN(const int limit,
                     PageSize(request->page_size(), "page_size"));
    ASSIGN_OR_RETURN(ListCursor cursor,
                     CursorFromPageToken(request->page_token(), "page_token"));
    // One extra row tells whether another page follows.
    ASSIGN_OR_RETURN(std::vector<v1::Model> models,
                     registry_->List(cursor, limit + 1));
    response->set_next_page_token(
        FillPage(std::move(models), limit, response->mutable_models()));
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

grpc::Status EmulatorsServiceImpl::GetModel(grpc::ServerContext*,
                                            const v1::GetModelRequest* request,
                                            v1::Model* response) {
  absl::Status status = [&]() -> absl::Status {
    RETURN_IF_ERROR(RequireId(request->model_id()));
    ASSIGN_OR_RETURN(*response, ModelView(registry_, request->model_id()));
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

absl::StatusOr<int64_t> EmulatorsServiceImpl::CheckedRowCount(
    const v1::QueryRequest& request) const {
  const bool nested = request.inputs_size() > 0;
  if (nested && (request.packed_size() > 0 || request.row_count() != 0)) {
    return absl::InvalidArgumentError(
        "inputs: set either packed and row_count or (deprecated) inputs, "
        "not both");
  }
  if (request.row_count() < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("row_count: must be >= 0, got ", request.row_count()));
  }
  const int64_t rows = nested ? request.inputs_size() : request.row_count();
  if (rows > max_query_rows_) {
    return absl::InvalidArgumentError(absl::StrCat(
        nested ? "inputs" : "row_count", ": at most ", max_query_rows_,
        " rows (the server's max_query_rows), got ", rows));
  }
  return rows;
}

absl::StatusOr<EmulatorsServiceImpl::PreparedQuery>
EmulatorsServiceImpl::PrepareQuery(const v1::QueryRequest& request) const {
  RETURN_IF_ERROR(RequireId(request.model_id()));
  // The request's own limits come before any lookup of its model.
  ASSIGN_OR_RETURN(const int64_t rows, CheckedRowCount(request));
  const bool nested = request.inputs_size() > 0;
  PreparedQuery query;
  query.nested = nested;
  query.rows = rows;
  ASSIGN_OR_RETURN(ModelRegistry::Loaded model,
                   registry_->Load(request.model_id()));
  // A controller reads its own inputs (QueryController).
  query.controller = std::move(model.controller);
  if (query.controller != nullptr) return query;
  query.emulator = std::move(model.emulator);
  const int width = query.emulator->num_inputs();
  if (nested) {
    ASSIGN_OR_RETURN(const MatrixXd inputs,
                     api::MatrixFromRows(request.inputs(), width, "inputs"));
    query.input_columns = inputs.transpose();
  } else {
    ASSIGN_OR_RETURN(
        query.input_columns,
        api::ColumnsFromPacked(request.packed(), rows, width, "packed"));
  }
  return query;
}

absl::Status EmulatorsServiceImpl::Evaluate(const PreparedQuery& query,
                                            bool want_jacobian,
                                            MatrixXd* output_columns,
                                            std::vector<MatrixXd>* jacobians) {
  const absl::Time start = absl::Now();
  RETURN_IF_ERROR(
      query.emulator->QueryColumns(query.input_columns, output_columns,
                                   want_jacobian ? jacobians : nullptr));
  if (metrics_.rows != nullptr) {
    metrics_.rows->Increment(query.input_columns.cols());
  }
  if (metrics_.duration_seconds != nullptr) {
    metrics_.duration_seconds->Observe(
        absl::ToDoubleSeconds(absl::Now() - start));
  }
  return absl::OkStatus();
}

size_t EmulatorsServiceImpl::AnswerBytesPerRow(const TrainedEmulator& emulator,
                                               bool want_jacobian) {
  const size_t outputs = emulator.num_outputs();
  const size_t values =
      outputs + (want_jacobian ? outputs * emulator.num_inputs() : 0);
  // 8 bytes a double, and for the nested layout each Row's tags and
  // lengths (at most 8 bytes, twice with Jacobians).
  return 8 * values + 16;
}

grpc::Status EmulatorsServiceImpl::Query(grpc::ServerContext*,
                                         const v1::QueryRequest* request,
                                         v1::QueryResponse* response) {
  absl::Status status = [&]() -> absl::Status {
    ASSIGN_OR_RETURN(const PreparedQuery query, PrepareQuery(*request));
    const int64_t rows = query.rows;
    if (query.controller != nullptr) {
      return QueryController(*query.controller, *request, rows, response);
    }
    const size_t per_row =
        AnswerBytesPerRow(*query.emulator, request->want_jacobian());
    if (rows * per_row > kMaxAnswerBytes) {
      return absl::InvalidArgumentError(absl::StrCat(
          query.nested ? "inputs" : "row_count", ": the answer to ", rows,
          " rows would exceed 4 MB, gRPC's default receive limit (at most ",
          kMaxAnswerBytes / per_row, " rows a call",
          request->want_jacobian() ? " with Jacobians" : "",
          " for this model): use QueryStream"));
    }
    MatrixXd output_columns;
    std::vector<MatrixXd> jacobians;
    RETURN_IF_ERROR(
        Evaluate(query, request->want_jacobian(), &output_columns, &jacobians));
    if (query.nested) {
      api::MatrixToRows(output_columns.transpose(),
                        response->mutable_outputs());
      for (const MatrixXd& jacobian : jacobians) {
        api::MatrixToFlatRow(jacobian, response->mutable_jacobians());
      }
    } else {
      api::ColumnsToPacked(output_columns, 0, rows,
                           response->mutable_packed_outputs());
      api::MatricesToPacked(jacobians, 0, jacobians.size(),
                            response->mutable_packed_jacobians());
    }
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

grpc::Status EmulatorsServiceImpl::QueryStream(
    grpc::ServerContext* context, const v1::QueryRequest* request,
    grpc::ServerWriter<v1::QueryChunk>* writer) {
  absl::Status status = [&]() -> absl::Status {
    if (request->inputs_size() > 0) {
      return absl::InvalidArgumentError(
          "inputs: QueryStream takes packed rows only (packed and "
          "row_count)");
    }
    ASSIGN_OR_RETURN(const PreparedQuery query, PrepareQuery(*request));
    if (query.controller != nullptr) {
      return absl::InvalidArgumentError(absl::StrCat(
          "model_id: ", request->model_id(),
          " is a controller; QueryStream answers emulators (use Query)"));
    }
    // One evaluation of every row, as Query's, so both answer the same
    // bits; only the answer is cut into chunks.
    MatrixXd output_columns;
    std::vector<MatrixXd> jacobians;
    RETURN_IF_ERROR(
        Evaluate(query, request->want_jacobian(), &output_columns, &jacobians));
    const int64_t rows = output_columns.cols();
    const int64_t per_chunk = std::max<int64_t>(
        1, kChunkBytes /
               AnswerBytesPerRow(*query.emulator, request->want_jacobian()));
    for (int64_t first = 0; first < rows; first += per_chunk) {
      const int64_t count = std::min(per_chunk, rows - first);
      v1::QueryChunk chunk;
      chunk.set_first_row(static_cast<int32_t>(first));
      chunk.set_row_count(static_cast<int32_t>(count));
      api::ColumnsToPacked(output_columns, first, count,
                           chunk.mutable_packed_outputs());
      if (!jacobians.empty()) {
        api::MatricesToPacked(jacobians, first, count,
                              chunk.mutable_packed_jacobians());
      }
      if (context->IsCancelled() || !writer->Write(chunk)) {
        return absl::CancelledError("the client went away");
      }
    }
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

grpc::Status EmulatorsServiceImpl::DeleteModel(
    grpc::ServerContext*, const v1::DeleteModelRequest* request,
    v1::DeleteModelResponse*) {
  absl::Status status = RequireId(request->model_id());
  if (status.ok()) status = registry_->Delete(request->model_id());
  return api::ToGrpcStatus(status);
}

grpc::Status EmulatorsServiceImpl::ExportModel(
    grpc::ServerContext*, const v1::ExportModelRequest* request,
    v1::ExportModelResponse* response) {
  absl::Status status = [&]() -> absl::Status {
    RETURN_IF_ERROR(RequireId(request->model_id()));
    ASSIGN_OR_RETURN(*response->mutable_model(),
                     ModelView(registry_, request->model_id()));
    // A controller's text is exported as stored (it has no metadata block).
    ASSIGN_OR_RETURN(const bool controller,
                     registry_->IsController(request->model_id()));
    if (controller) {
      ASSIGN_OR_RETURN(*response->mutable_serialized(),
                       registry_->Export(request->model_id()));
      return absl::OkStatus();
    }
    ASSIGN_OR_RETURN(std::shared_ptr<const TrainedEmulator> emulator,
                     registry_->Get(request->model_id()));
    ASSIGN_OR_RETURN(const std::string metadata,
                     MetadataToJson(response->model()));
    ASSIGN_OR_RETURN(emulator, emulator->WithMetadata(metadata));
    response->set_serialized(emulator->Serialize());
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

grpc::Status EmulatorsServiceImpl::ImportModel(
    grpc::ServerContext*, const v1::ImportModelRequest* request,
    v1::Model* response) {
  absl::Status status = [&]() -> absl::Status {
    if (request->serialized().empty()) {
      return absl::InvalidArgumentError("serialized: must not be empty");
    }
    if (request->serialized().size() > kMaxModelTextBytes) {
      return absl::InvalidArgumentError(
          absl::StrCat("serialized: must be at most ", kMaxModelTextBytes,
                       " bytes, got ", request->serialized().size()));
    }
    RETURN_IF_ERROR(api::CheckText(request->display_name(), "display_name",
                                   api::kMaxDisplayNameBytes));
    // A controller's text carries no metadata block (see ExportModel).
    if (ControllerModel::IsControllerText(request->serialized())) {
      ASSIGN_OR_RETURN(*response, registry_->Import(request->serialized(),
                                                    request->display_name()));
      return absl::OkStatus();
    }
    ASSIGN_OR_RETURN(std::shared_ptr<const TrainedEmulator> emulator,
                     TrainedEmulator::Parse(request->serialized()));
    v1::Model exported;
    if (!emulator->metadata().empty()) {
      ASSIGN_OR_RETURN(exported, MetadataFromJson(emulator->metadata()));
      RETURN_IF_ERROR(CheckExportedMetadata(exported, *emulator));
    }
    ASSIGN_OR_RETURN(*response, registry_->Import(request->serialized(),
                                                  request->display_name()));
    RestoreTrainingFields(exported, response);
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

}  // namespace roboemu::server

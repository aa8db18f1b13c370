#include "server/emulators_service.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "api/grpc_status.h"
#include "api/query_conversions.h"
#include "api/text_fields.h"
#include "core/base/status_macros.h"
#include "server/page_tokens.h"

namespace roboemu::server {
namespace {

absl::Status RequireId(absl::string_view id) {
  return api::CheckId(id, "model_id");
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
    ASSIGN_OR_RETURN(*response, registry_->GetMetadata(request->model_id()));
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

grpc::Status EmulatorsServiceImpl::Query(grpc::ServerContext*,
                                         const v1::QueryRequest* request,
                                         v1::QueryResponse* response) {
  absl::Status status = [&]() -> absl::Status {
    RETURN_IF_ERROR(RequireId(request->model_id()));
    if (request->inputs_size() > max_query_rows_) {
      return absl::InvalidArgumentError(absl::StrCat(
          "inputs: at most ", max_query_rows_,
          " rows (the server's max_query_rows), got ", request->inputs_size()));
    }
    ASSIGN_OR_RETURN(std::shared_ptr<const TrainedEmulator> emulator,
                     registry_->Get(request->model_id()));
    ASSIGN_OR_RETURN(MatrixXd inputs,
                     api::MatrixFromRows(request->inputs(),
                                         emulator->num_inputs(), "inputs"));
    MatrixXd outputs;
    std::vector<MatrixXd> jacobians;
    RETURN_IF_ERROR(emulator->Query(
        inputs, &outputs, request->want_jacobian() ? &jacobians : nullptr));
    api::MatrixToRows(outputs, response->mutable_outputs());
    for (const MatrixXd& jacobian : jacobians) {
      api::MatrixToFlatRow(jacobian, response->mutable_jacobians());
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
                     registry_->GetMetadata(request->model_id()));
    ASSIGN_OR_RETURN(*response->mutable_serialized(),
                     registry_->Export(request->model_id()));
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
    ASSIGN_OR_RETURN(*response, registry_->Import(request->serialized(),
                                                  request->display_name()));
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

}  // namespace roboemu::server

// The Emulators gRPC service: a stateless adapter over ModelRegistry.
#ifndef ROBOEMU_SERVER_EMULATORS_SERVICE_H_
#define ROBOEMU_SERVER_EMULATORS_SERVICE_H_

#include <cstddef>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/base/eigen.h"
#include "core/emulator/trained_emulator.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "server/metrics.h"
#include "server/model_registry.h"

namespace roboemu::server {

// Where Emulators.Query counts the calls it answers; neither owned, either
// may be null.
struct QueryMetrics {
  Histogram* duration_seconds = nullptr;
  Counter* rows = nullptr;
};

// Thread-safe; queries run concurrently on shared immutable emulators.
class EmulatorsServiceImpl final : public v1::Emulators::Service {
 public:
  // Rows per Query request, by default.
  static constexpr int kMaxQueryRows = 100000;
  // Largest unary Query answer: gRPC's default receive limit (4 MiB) less
  // room for the message framing.
  static constexpr size_t kMaxAnswerBytes = (4 << 20) - (64 << 10);
  // Answer bytes per QueryStream chunk, about.
  static constexpr size_t kChunkBytes = 1 << 20;
  // Largest model text ImportModel takes: its ExportModel answer, the text
  // and the metadata, then fits gRPC's default 4 MiB receive limit.
  static constexpr size_t kMaxModelTextBytes = (4 << 20) - (128 << 10);

  // `registry` is not owned. Query refuses more than `max_query_rows` rows
  // (InvalidArgument naming the limit).
  explicit EmulatorsServiceImpl(ModelRegistry* registry,
                                int max_query_rows = kMaxQueryRows,
                                QueryMetrics metrics = QueryMetrics())
      : registry_(registry),
        max_query_rows_(max_query_rows),
        metrics_(metrics) {}

  grpc::Status ListModels(grpc::ServerContext* context,
                          const v1::ListModelsRequest* request,
                          v1::ListModelsResponse* response) override;
  grpc::Status GetModel(grpc::ServerContext* context,
                        const v1::GetModelRequest* request,
                        v1::Model* response) override;
  grpc::Status Query(grpc::ServerContext* context,
                     const v1::QueryRequest* request,
                     v1::QueryResponse* response) override;
  grpc::Status QueryStream(grpc::ServerContext* context,
                           const v1::QueryRequest* request,
                           grpc::ServerWriter<v1::QueryChunk>* writer) override;
  grpc::Status DeleteModel(grpc::ServerContext* context,
                           const v1::DeleteModelRequest* request,
                           v1::DeleteModelResponse* response) override;
  grpc::Status ExportModel(grpc::ServerContext* context,
                           const v1::ExportModelRequest* request,
                           v1::ExportModelResponse* response) override;
  grpc::Status ImportModel(grpc::ServerContext* context,
                           const v1::ImportModelRequest* request,
                           v1::Model* response) override;

 private:
  // A checked Query request: its row count and model; for an emulator its
  // inputs, one column per row, and whether they came as (deprecated) rows.
  struct PreparedQuery {
    int64_t rows = 0;
    std::shared_ptr<const ControllerModel> controller;
    std::shared_ptr<const TrainedEmulator> emulator;
    MatrixXd input_columns;
    bool nested = false;
  };
  // The request's row count (packed or nested) once the layout and the
  // server's max_query_rows allow it; InvalidArgument naming the field.
  absl::StatusOr<int64_t> CheckedRowCount(
      const v1::QueryRequest& request) const;
  absl::StatusOr<PreparedQuery> PrepareQuery(
      const v1::QueryRequest& request) const;
  // Queries the emulator on every row at once (*output_columns: one column
  // per row) and counts it in metrics_.
  absl::Status Evaluate(const PreparedQuery& query, bool want_jacobian,
                        MatrixXd* output_columns,
                        std::vector<MatrixXd>* jacobians);
  // An upper bound of the answer's bytes per row, in either layout.
  static size_t AnswerBytesPerRow(const TrainedEmulator& emulator,
                                  bool want_jacobian);

  ModelRegistry* const registry_;  // Not owned.
  const int max_query_rows_;
  const QueryMetrics metrics_;
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_EMULATORS_SERVICE_H_

// Fuzzes the Emulators service's Query: bytes -> QueryRequest ->
// EmulatorsServiceImpl::Query (row decoding and validation, then a real
// TrainedEmulator::Query) on small fixed models in an in-memory store. The
// first byte picks the model the request names (en1, en3, dyn1, or the
// request's own model_id). Properties: every failure is a clean status; a
// success answers one output row (and one Jacobian) per input row, equal to
// querying the emulator directly.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "api/query_conversions.h"
#include "roboemu/v1/emulators.pb.h"
#include "server/emulators_service.h"
#include "server/in_memory_job_store.h"
#include "server/model_registry.h"
#include "tests/fuzz/fixed_models.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

namespace v1 = ::roboemu::v1;
using roboemu::TrainedEmulator;

// The service and its models, built once per process and never changed by
// a Query.
class QueryFixture {
 public:
  QueryFixture()
      : registry_(roboemu::server::ModelRegistry::Options{}, &store_),
        service_(&registry_) {
    for (const char* name : {"en1", "en3", "dyn1"}) {
      absl::StatusOr<std::shared_ptr<const TrainedEmulator>> emulator =
          roboemu::fuzz::FixedEmulator(name, 4);
      ROBOEMU_FUZZ_CHECK(emulator.ok(), emulator.status().ToString().c_str());
      absl::StatusOr<v1::Model> model =
          registry_.Import((*emulator)->Serialize(), name);
      ROBOEMU_FUZZ_CHECK(model.ok(), model.status().ToString().c_str());
      model_ids_.push_back(model->id());
    }
  }

  // Returns the id of model `selector`, or nullptr to keep the request's.
  const std::string* ModelId(uint8_t selector) const {
    const size_t i = selector % (model_ids_.size() + 1);
    return i < model_ids_.size() ? &model_ids_[i] : nullptr;
  }

  roboemu::server::ModelRegistry& registry() { return registry_; }
  roboemu::server::EmulatorsServiceImpl& service() { return service_; }

 private:
  roboemu::server::InMemoryJobStore store_;
  roboemu::server::ModelRegistry registry_;
  roboemu::server::EmulatorsServiceImpl service_;
  std::vector<std::string> model_ids_;
};

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Checks a successful response against a direct query of the emulator.
void CheckAnswer(const TrainedEmulator& emulator,
                 const v1::QueryRequest& request,
                 const v1::QueryResponse& response) {
  const int rows = request.inputs_size();
  ROBOEMU_FUZZ_CHECK(response.outputs_size() == rows,
                     "one output row per input row");
  ROBOEMU_FUZZ_CHECK(
      response.jacobians_size() == (request.want_jacobian() ? rows : 0),
      "one Jacobian per input row, only when asked");
  absl::StatusOr<roboemu::MatrixXd> inputs = roboemu::api::MatrixFromRows(
      request.inputs(), emulator.num_inputs(), "inputs");
  ROBOEMU_FUZZ_CHECK(inputs.ok(),
                     "the service accepted rows MatrixFromRows refuses");
  roboemu::MatrixXd outputs;
  std::vector<roboemu::MatrixXd> jacobians;
  const absl::Status direct = emulator.Query(
      *inputs, &outputs, request.want_jacobian() ? &jacobians : nullptr);
  ROBOEMU_FUZZ_CHECK(direct.ok(), direct.ToString().c_str());
  for (int r = 0; r < rows; ++r) {
    const v1::Row& row = response.outputs(r);
    ROBOEMU_FUZZ_CHECK(row.values_size() == emulator.num_outputs(),
                       "output row width");
    for (int o = 0; o < row.values_size(); ++o) {
      ROBOEMU_FUZZ_CHECK(SameBits(row.values(o), outputs(r, o)),
                         "service output differs from a direct query");
    }
    if (!request.want_jacobian()) continue;
    const v1::Row& jacobian = response.jacobians(r);
    ROBOEMU_FUZZ_CHECK(jacobian.values_size() ==
                           emulator.num_outputs() * emulator.num_inputs(),
                       "Jacobian size");
    for (int o = 0; o < emulator.num_outputs(); ++o) {
      for (int i = 0; i < emulator.num_inputs(); ++i) {
        ROBOEMU_FUZZ_CHECK(
            SameBits(jacobian.values(o * emulator.num_inputs() + i),
                     jacobians[r](o, i)),
            "service Jacobian differs from a direct query (row-major)");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static QueryFixture* const fixture = new QueryFixture();
  if (size == 0) return 0;
  v1::QueryRequest request;
  if (!request.ParseFromArray(data + 1, static_cast<int>(size - 1))) return 0;
  if (const std::string* id = fixture->ModelId(data[0])) {
    request.set_model_id(*id);
  }
  v1::QueryResponse response;
  const grpc::Status status =
      fixture->service().Query(nullptr, &request, &response);
  if (!status.ok()) {
    ROBOEMU_FUZZ_CHECK(status.error_code() != grpc::StatusCode::UNKNOWN &&
                           status.error_code() != grpc::StatusCode::INTERNAL,
                       status.error_message().c_str());
    return 0;
  }
  absl::StatusOr<std::shared_ptr<const TrainedEmulator>> emulator =
      fixture->registry().Get(request.model_id());
  ROBOEMU_FUZZ_CHECK(emulator.ok(), "answered for an unknown model");
  CheckAnswer(**emulator, request, response);
  return 0;
}

// Fuzzes what clients store against what the server answers: bytes ->
// StartJobRequest, submitted kCopies times through TrainerServiceImpl (a
// refusal must be INVALID_ARGUMENT or RESOURCE_EXHAUSTED), and a fixed
// model imported under the request's display_name through
// EmulatorsServiceImpl. Property: every response that shows stored data
// (each page of ListJobs and ListModels, GetJob, GetModel, ExportModel) is
// smaller than gRPC's default 4 MB receive limit, and the pages list every
// stored job and model exactly once.
#include <google/protobuf/message.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "core/base/thread_pool.h"
#include "roboemu/v1/emulators.pb.h"
#include "roboemu/v1/trainer.pb.h"
#include "server/emulators_service.h"
#include "server/in_memory_job_store.h"
#include "server/job_manager.h"
#include "server/model_registry.h"
#include "server/trainer_service.h"
#include "tests/fuzz/fixed_models.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_jobs.h"

namespace {

namespace v1 = ::roboemu::v1;

// Copies of the request stored: at the 64 KiB request limit they hold
// 5 MB, more than one page may.
constexpr int kCopies = 80;
constexpr size_t kReceiveLimit = 4 << 20;

void CheckFits(const google::protobuf::Message& response, const char* what) {
  ROBOEMU_FUZZ_CHECK(
      response.ByteSizeLong() < kReceiveLimit,
      absl::StrCat(what, " is ", response.ByteSizeLong(), " bytes").c_str());
}

void CheckRefusal(const grpc::Status& status) {
  ROBOEMU_FUZZ_CHECK(
      status.error_code() == grpc::StatusCode::INVALID_ARGUMENT ||
          status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED,
      absl::StrCat(status.error_code(), ": ", status.error_message()).c_str());
}

// Lists every page of `list` (ListJobs or ListModels), checking each;
// returns the ids of the `items` of all pages.
template <typename Request, typename Response, typename List, typename Items>
std::vector<std::string> ListAll(List list, Items items) {
  std::vector<std::string> ids;
  Request request;
  request.set_page_size(1000);
  for (int page = 0; page < 100; ++page) {
    Response response;
    const grpc::Status status = list(request, &response);
    ROBOEMU_FUZZ_CHECK(status.ok(), status.error_message().c_str());
    CheckFits(response, "a list page");
    for (const auto& item : items(response)) ids.push_back(item.id());
    if (response.next_page_token().empty()) return ids;
    request.set_page_token(response.next_page_token());
  }
  ROBOEMU_FUZZ_CHECK(false, "more than 100 pages");
  return ids;
}

void CheckEachOnce(const std::vector<std::string>& listed,
                   const std::vector<std::string>& stored, const char* what) {
  ROBOEMU_FUZZ_CHECK(
      listed.size() == stored.size() &&
          std::set<std::string>(listed.begin(), listed.end()) ==
              std::set<std::string>(stored.begin(), stored.end()),
      what);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static roboemu::ThreadPool* const pool = new roboemu::ThreadPool(1);
  static const std::string* const model_text = [] {
    absl::StatusOr<std::shared_ptr<const roboemu::TrainedEmulator>> emulator =
        roboemu::fuzz::FixedEmulator("en1", 4);
    ROBOEMU_FUZZ_CHECK(emulator.ok(), emulator.status().ToString().c_str());
    return new std::string((*emulator)->Serialize());
  }();
  v1::StartJobRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;

  // A fresh store per input, sized for the copies; small networks keep an
  // input fast.
  roboemu::server::InMemoryJobStore store;
  roboemu::server::JobManager::Options options;
  options.max_running_jobs = 1;
  options.max_queued_jobs = kCopies;
  options.max_hidden_units = 64;
  options.max_patterns_per_set = 1000;
  absl::StatusOr<std::unique_ptr<roboemu::server::JobManager>> manager =
      roboemu::server::JobManager::Create(options, &store, pool,
                                          roboemu::fuzz::UntrainedTraining());
  ROBOEMU_FUZZ_CHECK(manager.ok(), manager.status().ToString().c_str());
  roboemu::server::ModelRegistry registry(
      roboemu::server::ModelRegistry::Options{}, &store);
  roboemu::server::TrainerServiceImpl trainer(
      roboemu::server::TrainerServiceImpl::Options{}, manager->get());
  roboemu::server::EmulatorsServiceImpl emulators(&registry);

  std::vector<std::string> job_ids;
  for (int i = 0; i < kCopies; ++i) {
    v1::StartJobResponse response;
    const grpc::Status status = trainer.StartJob(nullptr, &request, &response);
    if (!status.ok()) {
      CheckRefusal(status);
      break;
    }
    CheckFits(response, "StartJob's answer");
    job_ids.push_back(response.job_id());
  }
  std::vector<std::string> model_ids;
  for (const std::string& id : job_ids) {
    const roboemu::server::JobRecord done =
        roboemu::fuzz::AwaitEnd(**manager, id);
    if (!done.model_id.empty()) model_ids.push_back(done.model_id);
  }
  v1::ImportModelRequest import;
  import.set_serialized(*model_text);
  import.set_display_name(request.display_name());
  v1::Model imported;
  const grpc::Status import_status =
      emulators.ImportModel(nullptr, &import, &imported);
  if (import_status.ok()) {
    model_ids.push_back(imported.id());
  } else {
    CheckRefusal(import_status);
  }

  CheckEachOnce(
      ListAll<v1::ListJobsRequest, v1::ListJobsResponse>(
          [&](const v1::ListJobsRequest& r, v1::ListJobsResponse* out) {
            return trainer.ListJobs(nullptr, &r, out);
          },
          [](const v1::ListJobsResponse& r) -> const auto& {
            return r.jobs();
          }),
      job_ids, "ListJobs lists every job once");
  CheckEachOnce(
      ListAll<v1::ListModelsRequest, v1::ListModelsResponse>(
          [&](const v1::ListModelsRequest& r, v1::ListModelsResponse* out) {
            return emulators.ListModels(nullptr, &r, out);
          },
          [](const v1::ListModelsResponse& r) -> const auto& {
            return r.models();
          }),
      model_ids, "ListModels lists every model once");
  for (const std::string& id : job_ids) {
    v1::GetJobRequest get;
    get.set_job_id(id);
    v1::Job job;
    ROBOEMU_FUZZ_CHECK(trainer.GetJob(nullptr, &get, &job).ok(), id.c_str());
    CheckFits(job, "GetJob's answer");
  }
  for (const std::string& id : model_ids) {
    v1::GetModelRequest get;
    get.set_model_id(id);
    v1::Model model;
    ROBOEMU_FUZZ_CHECK(emulators.GetModel(nullptr, &get, &model).ok(),
                       id.c_str());
    CheckFits(model, "GetModel's answer");
    v1::ExportModelRequest export_request;
    export_request.set_model_id(id);
    v1::ExportModelResponse exported;
    ROBOEMU_FUZZ_CHECK(
        emulators.ExportModel(nullptr, &export_request, &exported).ok(),
        id.c_str());
    CheckFits(exported, "ExportModel's answer");
  }
  return 0;
}

// Fuzzes StartJob: bytes -> StartJobRequest -> TrainerServiceImpl::StartJob
// (preset resolution, field validation, the manager's limits, queueing) on
// a JobManager over an in-memory store whose train function returns an
// untrained network at once. Properties: a refusal is INVALID_ARGUMENT or
// RESOURCE_EXHAUSTED, never a crash or an internal error; an accepted
// request resolves to a spec and options the core validators accept, and
// its job publishes a model whose stored text parses back to itself.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "core/base/thread_pool.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/trained_emulator.h"
#include "core/nn/network.h"
#include "core/training/trainer.h"
#include "roboemu/v1/trainer.pb.h"
#include "server/in_memory_job_store.h"
#include "server/job_manager.h"
#include "server/resolved_job.h"
#include "server/trainer_service.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_jobs.h"

namespace {

namespace v1 = ::roboemu::v1;

void CheckAccepted(const v1::StartJobRequest& request,
                   const v1::StartJobResponse& response,
                   roboemu::server::JobManager& manager,
                   roboemu::server::InMemoryJobStore& store) {
  absl::StatusOr<roboemu::server::ResolvedJob> resolved =
      roboemu::server::ResolveStartJobRequest(request);
  ROBOEMU_FUZZ_CHECK(resolved.ok(),
                     "StartJob accepted an unresolvable request");
  const absl::Status spec_ok = roboemu::ValidateEmulatorSpec(resolved->spec);
  ROBOEMU_FUZZ_CHECK(spec_ok.ok(), spec_ok.ToString().c_str());
  const absl::Status options_ok =
      roboemu::ValidateTrainingOptions(resolved->options);
  ROBOEMU_FUZZ_CHECK(options_ok.ok(), options_ok.ToString().c_str());
  ROBOEMU_FUZZ_CHECK(!response.job_id().empty() &&
                         response.job().id() == response.job_id() &&
                         response.job().state() == v1::JOB_STATE_QUEUED,
                     "an accepted job is returned QUEUED under its id");

  const roboemu::server::JobRecord done =
      roboemu::fuzz::AwaitEnd(manager, response.job_id());
  ROBOEMU_FUZZ_CHECK(done.state == v1::JOB_STATE_SUCCEEDED, done.error.c_str());
  absl::StatusOr<roboemu::server::ModelRecord> model =
      store.GetModel(done.model_id);
  ROBOEMU_FUZZ_CHECK(model.ok(), model.status().ToString().c_str());
  absl::StatusOr<std::shared_ptr<const roboemu::TrainedEmulator>> parsed =
      roboemu::TrainedEmulator::Parse(model->emulator);
  ROBOEMU_FUZZ_CHECK(parsed.ok(), parsed.status().ToString().c_str());
  ROBOEMU_FUZZ_CHECK((*parsed)->Serialize() == model->emulator,
                     "the published model's text does not round-trip");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static roboemu::ThreadPool* const pool = new roboemu::ThreadPool(1);
  v1::StartJobRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;

  // A fresh store and manager per input: no input changes the next one's
  // outcome (queue and store limits start empty every time).
  roboemu::server::InMemoryJobStore store;
  roboemu::server::JobManager::Options options;
  options.max_running_jobs = 1;
  absl::StatusOr<std::unique_ptr<roboemu::server::JobManager>> manager =
      roboemu::server::JobManager::Create(options, &store, pool,
                                          roboemu::fuzz::UntrainedTraining());
  ROBOEMU_FUZZ_CHECK(manager.ok(), manager.status().ToString().c_str());
  roboemu::server::TrainerServiceImpl service(
      roboemu::server::TrainerServiceImpl::Options{}, manager->get());

  v1::StartJobResponse response;
  const grpc::Status status = service.StartJob(nullptr, &request, &response);
  if (status.ok()) {
    CheckAccepted(request, response, **manager, store);
  } else {
    ROBOEMU_FUZZ_CHECK(
        status.error_code() == grpc::StatusCode::INVALID_ARGUMENT ||
            status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED,
        absl::StrCat(status.error_code(), ": ", status.error_message())
            .c_str());
  }
  return 0;
}

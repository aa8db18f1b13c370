#include "tests/fuzz/fuzz_jobs.h"

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "api/job_states.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/encoding.h"
#include "core/nn/network.h"
#include "tests/fuzz/fuzz_check.h"

namespace roboemu::fuzz {

server::TrainFunction UntrainedTraining() {
  return [](const server::ResolvedJob& job, ThreadPool*,
            const TrainingHooks&) -> absl::StatusOr<TrainingResult> {
    const EmulatorSpec& spec = job.spec;
    const TrainingOptions& options = job.options;
    // The network's widths follow the encoding (e.g. one output per sensor
    // for the per-sensor form); the per-output errors are vehicle-level.
    absl::StatusOr<FeatureEncoder> encoder =
        FeatureEncoder::Create(spec, job.encoding);
    if (!encoder.ok()) return encoder.status();
    TrainingResult result;
    result.network.num_inputs = encoder->num_features();
    result.network.hidden_units = options.hidden_units;
    result.network.hidden_layers = options.hidden_layers;
    result.network.num_outputs = encoder->num_network_outputs();
    result.network.weights = VectorXd::Zero(NumNetworkParameters(
        result.network.num_inputs, result.network.hidden_units,
        result.network.num_outputs, options.hidden_layers));
    result.test_rms_pct_per_output = VectorXd::Zero(NumOutputs(spec));
    return result;
  };
}

server::JobRecord AwaitEnd(server::JobManager& manager, const std::string& id) {
  for (int attempt = 0; attempt < 600; ++attempt) {
    const uint64_t seen = manager.generation();
    absl::StatusOr<server::JobRecord> record = manager.Get(id);
    ROBOEMU_FUZZ_CHECK(record.ok(), record.status().ToString().c_str());
    if (api::IsTerminal(record->state)) return *record;
    manager.WaitForUpdate(seen, absl::Milliseconds(100));
  }
  ROBOEMU_FUZZ_CHECK(false, "the job did not end within 60 s");
  return {};
}

}  // namespace roboemu::fuzz

#include "server/model_record_builder.h"

#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "api/model_conversions.h"
#include "api/training_conversions.h"
#include "core/base/status_macros.h"
#include "core/controller/controller_model.h"
#include "core/emulator/trained_emulator.h"
#include "roboemu/v1/emulators.pb.h"

namespace roboemu::server {

namespace {

// The metadata of a trained controller: docs/model.md §10's columns.
v1::Model DescribeController(const ControllerModel& model, const Task& task) {
  const ControllerOptions& o = model.controller().options();
  v1::Model metadata;
  metadata.set_kind(v1::EMULATOR_KIND_CONTROLLER);
  metadata.set_environment(task.environment.name);
  metadata.set_num_inputs(model.controller().num_inputs());
  metadata.set_network_inputs(model.controller().num_inputs());
  metadata.set_hidden_units(o.hidden_units);
  metadata.set_hidden_layers(o.hidden_layers);
  metadata.set_num_outputs(1);
  metadata.set_network_outputs(1);
  for (int i = 0; i < o.num_sensors; ++i) {
    metadata.add_input_names(absl::StrCat("r", i));
  }
  metadata.add_input_names("lane_cos");
  metadata.add_input_names("lane_sin");
  metadata.add_output_names("steer");
  return metadata;
}

}  // namespace

absl::StatusOr<ModelRecord> BuildModelRecord(const ResolvedJob& job,
                                             const JobRecord& record,
                                             const TrainingResult& result,
                                             std::string model_id) {
  v1::Model metadata;
  std::string text;
  if (job.controller.has_value()) {
    ASSIGN_OR_RETURN(Controller controller,
                     Controller::Create(job.controller->training.controller,
                                        result.network));
    ASSIGN_OR_RETURN(std::shared_ptr<const ControllerModel> model,
                     ControllerModel::Create(job.controller->task.name,
                                             std::move(controller)));
    metadata = DescribeController(*model, job.controller->task);
    text = model->Serialize();
  } else {
    ASSIGN_OR_RETURN(
        std::shared_ptr<const TrainedEmulator> emulator,
        TrainedEmulator::Create(job.spec, job.encoding, result.network));
    metadata = api::DescribeEmulator(*emulator);
    text = emulator->Serialize();
  }
  metadata.set_display_name(record.display_name);
  metadata.set_algorithm(api::AlgorithmToProto(job.options.algorithm));
  metadata.set_preset(job.preset);
  metadata.set_train_rms_pct(result.train_rms_pct);
  metadata.set_test_rms_pct(result.test_rms_pct);
  for (Eigen::Index i = 0; i < result.test_rms_pct_per_output.size(); ++i) {
    metadata.add_test_rms_pct_per_output(result.test_rms_pct_per_output(i));
  }
  metadata.set_cycles(result.cycles);
  metadata.set_wall_seconds(result.elapsed_seconds);
  ModelRecord model;
  model.id = std::move(model_id);
  model.job_id = record.id;
  model.create_time = record.end_time;
  model.metadata = metadata.SerializeAsString();
  model.emulator = std::move(text);
  return model;
}

}  // namespace roboemu::server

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
    metadata =
        api::DescribeController(*model, job.controller->task.environment.name);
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

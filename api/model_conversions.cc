#include "api/model_conversions.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "api/training_conversions.h"
#include "api/world_conversions.h"

namespace roboemu::api {

void NetworkShapeToProto(const TrainedEmulator& emulator, v1::Model* model) {
  model->set_num_inputs(emulator.num_inputs());
  model->set_num_outputs(emulator.num_outputs());
  model->set_hidden_units(emulator.network().hidden_units);
  model->set_hidden_layers(emulator.network().hidden_layers);
  model->set_network_inputs(emulator.network().num_inputs);
  model->set_network_outputs(emulator.network().num_outputs);
  EncodingToProto(emulator.encoding(), model->mutable_encoding());
}

v1::Model DescribeEmulator(const TrainedEmulator& emulator) {
  v1::Model model;
  const EmulatorSpec& spec = emulator.spec();
  model.set_kind(EmulatorKindToProto(spec.kind));
  EmulatorSpecToProto(spec, model.mutable_spec());
  model.set_environment(
      spec.kind == EmulatorKind::kSensors ? spec.environment.name : "");
  NetworkShapeToProto(emulator, &model);
  for (const std::string& name : InputNames(spec)) model.add_input_names(name);
  for (const std::string& name : OutputNames(spec))
    model.add_output_names(name);
  return model;
}

v1::Model DescribeController(const ControllerModel& model,
                             absl::string_view environment) {
  const ControllerOptions& o = model.controller().options();
  v1::Model metadata;
  metadata.set_kind(v1::EMULATOR_KIND_CONTROLLER);
  metadata.set_task(model.task());
  metadata.set_environment(std::string(environment));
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

}  // namespace roboemu::api

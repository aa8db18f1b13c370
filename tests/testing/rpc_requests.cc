#include "tests/testing/rpc_requests.h"

namespace roboemu::testing {

v1::StartJobRequest SmallJob(int64_t cycles, uint64_t seed) {
  v1::StartJobRequest request;
  request.set_preset("en1v4");
  request.mutable_options()->set_hidden_units(4);
  request.mutable_options()->set_training_patterns(40);
  request.mutable_options()->set_test_patterns(40);
  request.mutable_options()->set_max_cycles(cycles);
  request.mutable_options()->set_report_every(cycles > 100000 ? 1000 : 1);
  request.mutable_options()->set_seed(seed);
  request.set_display_name("small");
  return request;
}

v1::StartJobRequest SmallDynamicsJob(int64_t cycles) {
  v1::StartJobRequest request = SmallJob(cycles);
  request.set_preset("dyn1v1");
  request.set_display_name("small dynamics");
  return request;
}

v1::StartJobRequest SmallControllerJob(int steps, const std::string& sensors,
                                       const std::string& dynamics,
                                       const std::string& task) {
  v1::StartJobRequest request;
  v1::ControllerJob* job = request.mutable_controller();
  job->set_task(task);
  job->set_task_steps(30);
  job->set_sensors(sensors);
  job->set_dynamics(dynamics);
  job->set_hidden_units(4);
  job->set_hidden_layers(1);
  v1::ControllerStage* stage = job->add_stages();
  stage->set_adam_steps(steps);
  stage->set_rollout_steps(10);
  job->set_scenes_per_batch(2);
  job->set_validation_scenes(4);
  job->set_report_every(1);
  job->set_seed(1);
  request.set_display_name("small controller");
  return request;
}

namespace {

double QueryValue(int row, int column) {
  return 0.5 + 0.25 * row + 0.1 * column;
}

}  // namespace

v1::QueryRequest QueryRows(const std::string& model_id, int rows, int width) {
  v1::QueryRequest request;
  request.set_model_id(model_id);
  for (int r = 0; r < rows; ++r) {
    v1::Row* row = request.add_inputs();
    for (int c = 0; c < width; ++c) row->add_values(QueryValue(r, c));
  }
  return request;
}

v1::QueryRequest PackedQuery(const std::string& model_id, int rows, int width) {
  v1::QueryRequest request;
  request.set_model_id(model_id);
  request.set_row_count(rows);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < width; ++c) request.add_packed(QueryValue(r, c));
  }
  return request;
}

}  // namespace roboemu::testing

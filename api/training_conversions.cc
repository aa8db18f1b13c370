#include "api/training_conversions.h"

#include "absl/strings/str_cat.h"
#include "api/field_checks.h"
#include "core/base/status_macros.h"

namespace roboemu::api {

absl::StatusOr<EmulatorEncoding> EncodingFromProto(
    const v1::EmulatorEncoding& proto, const EmulatorEncoding& base,
    absl::string_view path) {
  EmulatorEncoding e = base;
  switch (proto.form()) {
    case v1::EMULATOR_FORM_UNSPECIFIED:
      break;
    case v1::EMULATOR_FORM_WHOLE_VEHICLE:
      e.form = EmulatorForm::kWholeVehicle;
      break;
    case v1::EMULATOR_FORM_PER_SENSOR:
      e.form = EmulatorForm::kPerSensor;
      break;
    case v1::EMULATOR_FORM_PER_SENSOR_SPLIT:
      e.form = EmulatorForm::kPerSensorSplit;
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(FieldPath(path, "form"), ": unknown value ",
                       static_cast<int>(proto.form())));
  }
  if (proto.has_heading_cos_sin()) e.heading_cos_sin = proto.heading_cos_sin();
  if (proto.has_relative_obstacles())
    e.relative_obstacles = proto.relative_obstacles();
  if (proto.has_straight_flag()) e.straight_flag = proto.straight_flag();
  if (proto.has_wall_flags()) e.wall_flags = proto.wall_flags();
  if (proto.has_obstacle_flags()) e.obstacle_flags = proto.obstacle_flags();
  return e;
}

absl::StatusOr<TrainingOptions> TrainingOptionsFromProto(
    const v1::TrainingOptions& proto, const TrainingOptions& base,
    absl::string_view path) {
  RETURN_IF_ERROR(CheckFinite(proto, path));
  TrainingOptions o = base;
  switch (proto.algorithm()) {
    case v1::ALGORITHM_UNSPECIFIED:
      break;
    case v1::ALGORITHM_ONLINE_FRESH:
      o.algorithm = Algorithm::kOnlineFresh;
      break;
    case v1::ALGORITHM_ONLINE_CYCLED:
      o.algorithm = Algorithm::kOnlineCycled;
      break;
    case v1::ALGORITHM_BATCH:
      o.algorithm = Algorithm::kBatch;
      break;
    case v1::ALGORITHM_RPROP:
      o.algorithm = Algorithm::kRprop;
      break;
    case v1::ALGORITHM_ADAM:
      o.algorithm = Algorithm::kAdam;
      break;
    case v1::ALGORITHM_LEVENBERG_MARQUARDT:
      o.algorithm = Algorithm::kLevenbergMarquardt;
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(FieldPath(path, "algorithm"), ": unknown value ",
                       static_cast<int>(proto.algorithm())));
  }
  switch (proto.precision()) {
    case v1::PRECISION_UNSPECIFIED:
      break;
    case v1::PRECISION_FLOAT:
      o.precision = Precision::kFloat;
      break;
    case v1::PRECISION_DOUBLE:
      o.precision = Precision::kDouble;
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(FieldPath(path, "precision"), ": unknown value ",
                       static_cast<int>(proto.precision())));
  }
#define ROBOEMU_OVERRIDE_(field) \
  if (proto.has_##field()) o.field = proto.field()
  ROBOEMU_OVERRIDE_(hidden_units);
  ROBOEMU_OVERRIDE_(training_patterns);
  ROBOEMU_OVERRIDE_(test_patterns);
  ROBOEMU_OVERRIDE_(seed);
  ROBOEMU_OVERRIDE_(hidden_init_scale);
  ROBOEMU_OVERRIDE_(output_init_range);
  ROBOEMU_OVERRIDE_(learning_rate_hidden);
  ROBOEMU_OVERRIDE_(learning_rate_output);
  ROBOEMU_OVERRIDE_(adaptive_rates);
  ROBOEMU_OVERRIDE_(rate_increase);
  ROBOEMU_OVERRIDE_(rate_decrease);
  ROBOEMU_OVERRIDE_(reverse_bad_steps);
  ROBOEMU_OVERRIDE_(momentum);
  ROBOEMU_OVERRIDE_(weight_noise);
  ROBOEMU_OVERRIDE_(stall_cycles);
  ROBOEMU_OVERRIDE_(stall_relative_improvement);
  ROBOEMU_OVERRIDE_(noise_scale);
  ROBOEMU_OVERRIDE_(adam_learning_rate);
  ROBOEMU_OVERRIDE_(adam_beta1);
  ROBOEMU_OVERRIDE_(adam_beta2);
  ROBOEMU_OVERRIDE_(adam_epsilon);
  ROBOEMU_OVERRIDE_(adam_decay);
  ROBOEMU_OVERRIDE_(adam_decay_cycles);
  ROBOEMU_OVERRIDE_(adam_min_learning_rate);
  ROBOEMU_OVERRIDE_(adam_minibatches);
  ROBOEMU_OVERRIDE_(rprop_initial_step);
  ROBOEMU_OVERRIDE_(rprop_increase);
  ROBOEMU_OVERRIDE_(rprop_decrease);
  ROBOEMU_OVERRIDE_(rprop_min_step);
  ROBOEMU_OVERRIDE_(rprop_max_step);
  ROBOEMU_OVERRIDE_(lm_initial_damping);
  ROBOEMU_OVERRIDE_(lm_damping_increase);
  ROBOEMU_OVERRIDE_(lm_damping_decrease);
  ROBOEMU_OVERRIDE_(lm_max_damping);
  ROBOEMU_OVERRIDE_(max_cycles);
  ROBOEMU_OVERRIDE_(target_rms_pct);
  ROBOEMU_OVERRIDE_(max_seconds);
  ROBOEMU_OVERRIDE_(chunk_size);
  ROBOEMU_OVERRIDE_(max_threads);
  ROBOEMU_OVERRIDE_(report_every);
  ROBOEMU_OVERRIDE_(evaluate_test_at_reports);
  ROBOEMU_OVERRIDE_(hidden_layers);
  ROBOEMU_OVERRIDE_(checkpoint_every);
#undef ROBOEMU_OVERRIDE_
  RETURN_IF_ERROR(RenameField(ValidateTrainingOptions(o), "training", path));
  return o;
}

void EncodingToProto(const EmulatorEncoding& encoding,
                     v1::EmulatorEncoding* proto) {
  switch (encoding.form) {
    case EmulatorForm::kPerSensor:
      proto->set_form(v1::EMULATOR_FORM_PER_SENSOR);
      break;
    case EmulatorForm::kPerSensorSplit:
      proto->set_form(v1::EMULATOR_FORM_PER_SENSOR_SPLIT);
      break;
    default:
      proto->set_form(v1::EMULATOR_FORM_WHOLE_VEHICLE);
  }
  proto->set_heading_cos_sin(encoding.heading_cos_sin);
  proto->set_relative_obstacles(encoding.relative_obstacles);
  proto->set_straight_flag(encoding.straight_flag);
  proto->set_wall_flags(encoding.wall_flags);
  proto->set_obstacle_flags(encoding.obstacle_flags);
}

v1::Algorithm AlgorithmToProto(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::kOnlineFresh:
      return v1::ALGORITHM_ONLINE_FRESH;
    case Algorithm::kOnlineCycled:
      return v1::ALGORITHM_ONLINE_CYCLED;
    case Algorithm::kBatch:
      return v1::ALGORITHM_BATCH;
    case Algorithm::kRprop:
      return v1::ALGORITHM_RPROP;
    case Algorithm::kAdam:
      return v1::ALGORITHM_ADAM;
    case Algorithm::kLevenbergMarquardt:
      return v1::ALGORITHM_LEVENBERG_MARQUARDT;
  }
  return v1::ALGORITHM_UNSPECIFIED;
}

v1::StopReason StopReasonToProto(StopReason reason) {
  switch (reason) {
    case StopReason::kMaxCycles:
      return v1::STOP_REASON_MAX_CYCLES;
    case StopReason::kTargetReached:
      return v1::STOP_REASON_TARGET_REACHED;
    case StopReason::kTimeLimit:
      return v1::STOP_REASON_TIME_LIMIT;
    case StopReason::kStopRequested:
      return v1::STOP_REASON_STOP_REQUESTED;
  }
  return v1::STOP_REASON_UNSPECIFIED;
}

void CurvePointToProto(const CycleReport& point, v1::CurvePoint* proto) {
  proto->set_cycle(point.cycle);
  proto->set_train_rms_pct(point.train_rms_pct);
  proto->set_test_rms_pct(point.test_rms_pct);
  proto->set_learning_rate_hidden(point.learning_rate_hidden);
  proto->set_learning_rate_output(point.learning_rate_output);
  proto->set_elapsed_seconds(point.elapsed_seconds);
  proto->set_noise_applied(point.noise_applied);
  proto->set_step_reversed(point.step_reversed);
  proto->set_cost(point.cost);
  proto->set_success_rate(point.success_rate);
  proto->set_collision_rate(point.collision_rate);
}

}  // namespace roboemu::api

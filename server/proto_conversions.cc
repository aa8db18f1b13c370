#include "server/proto_conversions.h"

#include <google/protobuf/descriptor.h>

#include <cmath>
#include <cstdint>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "core/emulator/emulator_training.h"
#include "core/emulator/presets.h"
#include "core/base/status_macros.h"

namespace roboemu::server {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

std::string Join(absl::string_view path, absl::string_view field) {
  if (path.empty()) return std::string(field);
  return absl::StrCat(path, ".", field);
}

absl::Status NonFinite(absl::string_view path, double value) {
  return absl::InvalidArgumentError(
      absl::StrCat(path, ": must be finite, got ", value));
}

}  // namespace

absl::Status CheckFinite(const Message& message, absl::string_view path) {
  const Reflection* reflection = message.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  reflection->ListFields(message, &fields);
  for (const FieldDescriptor* field : fields) {
    const std::string name = Join(path, field->name());
    if (field->is_repeated()) {
      const int size = reflection->FieldSize(message, field);
      for (int i = 0; i < size; ++i) {
        const std::string item = absl::StrCat(name, "[", i, "]");
        switch (field->cpp_type()) {
          case FieldDescriptor::CPPTYPE_DOUBLE: {
            const double v = reflection->GetRepeatedDouble(message, field, i);
            if (!std::isfinite(v)) return NonFinite(item, v);
            break;
          }
          case FieldDescriptor::CPPTYPE_FLOAT: {
            const float v = reflection->GetRepeatedFloat(message, field, i);
            if (!std::isfinite(v)) return NonFinite(item, v);
            break;
          }
          case FieldDescriptor::CPPTYPE_MESSAGE:
            RETURN_IF_ERROR(CheckFinite(
                reflection->GetRepeatedMessage(message, field, i), item));
            break;
          default:
            break;
        }
      }
      continue;
    }
    switch (field->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE: {
        const double v = reflection->GetDouble(message, field);
        if (!std::isfinite(v)) return NonFinite(name, v);
        break;
      }
      case FieldDescriptor::CPPTYPE_FLOAT: {
        const float v = reflection->GetFloat(message, field);
        if (!std::isfinite(v)) return NonFinite(name, v);
        break;
      }
      case FieldDescriptor::CPPTYPE_MESSAGE:
        RETURN_IF_ERROR(
            CheckFinite(reflection->GetMessage(message, field), name));
        break;
      default:
        break;
    }
  }
  return absl::OkStatus();
}

absl::Status RenameField(const absl::Status& status, absl::string_view from,
                         absl::string_view to) {
  if (status.ok()) return status;
  absl::string_view message = status.message();
  if (!absl::ConsumePrefix(&message, from)) return status;
  // "from" names a whole segment: "vehicle." or "vehicle:".
  if (!message.empty() && message[0] != '.' && message[0] != ':' &&
      message[0] != '[') {
    return status;
  }
  return absl::Status(status.code(), absl::StrCat(to, message));
}

absl::StatusOr<VehicleGeometry> VehicleFromProto(
    const v1::VehicleGeometry& proto, const VehicleGeometry& base,
    absl::string_view path) {
  RETURN_IF_ERROR(CheckFinite(proto, path));
  VehicleGeometry v = base;
  if (proto.has_width()) v.width = proto.width();
  if (proto.has_dist_axle_rear()) v.dist_axle_rear = proto.dist_axle_rear();
  if (proto.has_dist_axle_front()) v.dist_axle_front = proto.dist_axle_front();
  if (proto.has_sensor_range()) v.sensor_range = proto.sensor_range();
  if (proto.has_right_sensors()) v.right_sensors = proto.right_sensors();
  if (proto.has_left_sensors()) v.left_sensors = proto.left_sensors();
  if (proto.has_front_sensors()) v.front_sensors = proto.front_sensors();
  if (proto.has_rear_sensors()) v.rear_sensors = proto.rear_sensors();
  RETURN_IF_ERROR(RenameField(ValidateVehicleGeometry(v), "vehicle", path));
  return v;
}

absl::StatusOr<DynamicsOptions> DynamicsFromProto(
    const v1::DynamicsOptions& proto, const DynamicsOptions& base,
    absl::string_view path) {
  RETURN_IF_ERROR(CheckFinite(proto, path));
  DynamicsOptions d = base;
  if (proto.has_dist_per_interval())
    d.dist_per_interval = proto.dist_per_interval();
  switch (proto.steering()) {
    case v1::STEERING_MODEL_UNSPECIFIED:
      break;
    case v1::STEERING_MODEL_SEED:
      d.steering = SteeringModel::kSeed;
      break;
    case v1::STEERING_MODEL_ACKERMANN:
      d.steering = SteeringModel::kAckermann;
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(Join(path, "steering"), ": unknown value ",
                       static_cast<int>(proto.steering())));
  }
  if (proto.has_steer_scale()) d.steer_scale = proto.steer_scale();
  if (proto.has_wheelbase()) d.wheelbase = proto.wheelbase();
  if (proto.has_max_steer()) d.max_steer = proto.max_steer();
  if (proto.has_vehicle_width()) d.vehicle_width = proto.vehicle_width();
  RETURN_IF_ERROR(RenameField(ValidateDynamicsOptions(d), "dynamics", path));
  return d;
}

absl::StatusOr<Environment> EnvironmentFromProto(const v1::Environment& proto,
                                                 absl::string_view path) {
  RETURN_IF_ERROR(CheckFinite(proto, path));
  Environment env;
  if (proto.walls_size() > 0) {
    env.name = proto.name().empty() ? "custom" : proto.name();
    for (int i = 0; i < proto.walls_size(); ++i) {
      const v1::Wall& wall = proto.walls(i);
      const double norm = std::hypot(wall.normal().x(), wall.normal().y());
      if (std::abs(norm - 1.0) > 1e-9) {
        return absl::InvalidArgumentError(
            absl::StrCat(Join(path, absl::StrCat("walls[", i, "].normal")),
                         ": must be a unit vector, got length ", norm));
      }
      env.walls.push_back(
          Wall{Vec2{wall.normal().x(), wall.normal().y()}, wall.offset()});
    }
  } else if (proto.name() == "open") {
    env.name = "open";
  } else {
    const double thickness =
        proto.has_wall_thickness() ? proto.wall_thickness() : 0.5;
    if (!(thickness >= 0.0)) {
      return absl::InvalidArgumentError(absl::StrCat(
          Join(path, "wall_thickness"), ": must be >= 0, got ", thickness));
    }
    absl::StatusOr<Environment> named = NamedEnvironment(
        proto.name().empty() ? "straight" : proto.name(), thickness);
    if (!named.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat(Join(path, "name"), ": must be one of ",
                       absl::StrJoin(NamedEnvironmentNames(), ", "),
                       " or walls given, got \"", proto.name(), "\""));
    }
    env = *std::move(named);
  }
  RETURN_IF_ERROR(RenameField(ValidateEnvironment(env), "environment", path));
  return env;
}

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
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(Join(path, "form"), ": unknown value ",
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
          absl::StrCat(Join(path, "algorithm"), ": unknown value ",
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
          absl::StrCat(Join(path, "precision"), ": unknown value ",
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

absl::StatusOr<EmulatorSpec> EmulatorSpecFromProto(
    const v1::EmulatorSpec& proto, absl::string_view path) {
  RETURN_IF_ERROR(CheckFinite(proto, path));
  const std::string base_name = proto.base().empty() ? "en1" : proto.base();
  absl::StatusOr<EmulatorSpec> base = StandardEmulatorSpec(base_name);
  if (!base.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat(Join(path, "base"), ": must be one of ",
                     absl::StrJoin(StandardEmulatorNames(), ", "), ", got \"",
                     base_name, "\""));
  }
  EmulatorSpec spec = *std::move(base);
  if (!proto.name().empty()) spec.name = proto.name();
  ASSIGN_OR_RETURN(spec.vehicle, VehicleFromProto(proto.vehicle(), spec.vehicle,
                                                  Join(path, "vehicle")));
  if (proto.has_environment()) {
    ASSIGN_OR_RETURN(
        spec.environment,
        EnvironmentFromProto(proto.environment(), Join(path, "environment")));
    if (proto.environment().has_wall_thickness()) {
      spec.wall_thickness = proto.environment().wall_thickness();
    }
  }
  if (proto.has_num_obstacles()) spec.num_obstacles = proto.num_obstacles();
  auto range = [](const v1::Range& r) { return Range{r.lo(), r.hi()}; };
  if (proto.has_x()) spec.x = range(proto.x());
  if (proto.has_y()) spec.y = range(proto.y());
  if (proto.has_theta()) spec.theta = range(proto.theta());
  if (proto.has_obstacle_x()) spec.obstacle_x = range(proto.obstacle_x());
  if (proto.has_obstacle_y()) spec.obstacle_y = range(proto.obstacle_y());
  if (proto.has_obstacle_theta())
    spec.obstacle_theta = range(proto.obstacle_theta());
  DynamicsOptions dynamics_base = spec.dynamics;
  dynamics_base.vehicle_width = spec.vehicle.width;
  ASSIGN_OR_RETURN(spec.dynamics,
                   DynamicsFromProto(proto.dynamics(), dynamics_base,
                                     Join(path, "dynamics")));
  if (proto.has_zero_angle_probability()) {
    spec.zero_angle_probability = proto.zero_angle_probability();
  }
  absl::Status status = ValidateEmulatorSpec(spec);
  status = RenameField(status, "emulator", path);
  status = RenameField(status, "vehicle", Join(path, "vehicle"));
  status = RenameField(status, "dynamics", Join(path, "dynamics"));
  status = RenameField(status, "environment", Join(path, "environment"));
  RETURN_IF_ERROR(status);
  return spec;
}

absl::StatusOr<Pose> PoseFromProto(const v1::Pose& proto,
                                   absl::string_view path) {
  RETURN_IF_ERROR(CheckFinite(proto, path));
  return Pose{proto.x(), proto.y(), proto.theta()};
}

absl::StatusOr<Control> ControlFromProto(const v1::Control& proto,
                                         const DynamicsOptions& dynamics,
                                         absl::string_view path) {
  RETURN_IF_ERROR(CheckFinite(proto, path));
  Control control{proto.go(), proto.turn(), proto.angle()};
  RETURN_IF_ERROR(
      RenameField(ValidateControl(dynamics, control), "control", path));
  return control;
}

absl::StatusOr<ResolvedJob> ResolveStartJobRequest(
    const v1::StartJobRequest& request) {
  RETURN_IF_ERROR(CheckFinite(request, ""));
  ResolvedJob job;
  bool have_spec = false;
  if (!request.preset().empty()) {
    absl::StatusOr<Preset> preset = FindPreset(request.preset());
    if (!preset.ok()) {
      std::vector<std::string> names;
      for (const Preset& p : AllPresets()) names.push_back(p.name);
      return absl::InvalidArgumentError(
          absl::StrCat("preset: must be one of ", absl::StrJoin(names, ", "),
                       ", got \"", request.preset(), "\""));
    }
    job.preset = preset->name;
    job.options = preset->options;
    job.encoding = preset->encoding;
    absl::StatusOr<EmulatorSpec> spec = StandardEmulatorSpec(preset->emulator);
    if (!spec.ok()) {
      return absl::InternalError(
          absl::StrCat("preset ", preset->name, ": ", spec.status().message()));
    }
    job.spec = *std::move(spec);
    have_spec = true;
  }
  switch (request.emulator_case()) {
    case v1::StartJobRequest::kStandardEmulator: {
      absl::StatusOr<EmulatorSpec> spec =
          StandardEmulatorSpec(request.standard_emulator());
      if (!spec.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat("standard_emulator: must be one of ",
                         absl::StrJoin(StandardEmulatorNames(), ", "),
                         ", got \"", request.standard_emulator(), "\""));
      }
      job.spec = *std::move(spec);
      have_spec = true;
      break;
    }
    case v1::StartJobRequest::kCustomEmulator: {
      ASSIGN_OR_RETURN(
          job.spec,
          EmulatorSpecFromProto(request.custom_emulator(), "custom_emulator"));
      have_spec = true;
      break;
    }
    case v1::StartJobRequest::EMULATOR_NOT_SET:
      break;
  }
  if (!have_spec) {
    return absl::InvalidArgumentError(
        "emulator: a preset, standard_emulator or custom_emulator is required");
  }
  ASSIGN_OR_RETURN(job.options, TrainingOptionsFromProto(
                                    request.options(), job.options, "options"));
  if (request.options().has_encoding()) {
    ASSIGN_OR_RETURN(job.encoding,
                     EncodingFromProto(request.options().encoding(),
                                       job.encoding, "options.encoding"));
  }
  // Whether an encoding applies depends on the emulator (e.g. the straight
  // flag is for dynamics only) and the algorithm.
  RETURN_IF_ERROR(RenameField(ValidateEmulatorTraining(job.spec, job.encoding, job.options),
                              "training", "options"));
  return job;
}

absl::StatusOr<MatrixXd> MatrixFromRows(
    const google::protobuf::RepeatedPtrField<v1::Row>& rows, int width,
    absl::string_view path) {
  MatrixXd matrix(rows.size(), width);
  for (int r = 0; r < rows.size(); ++r) {
    const v1::Row& row = rows.Get(r);
    if (row.values_size() != width) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, "[", r, "]: must have ", width, " values, got ",
                       row.values_size()));
    }
    for (int c = 0; c < width; ++c) {
      const double v = row.values(c);
      if (!std::isfinite(v)) {
        return NonFinite(absl::StrCat(path, "[", r, "].values[", c, "]"), v);
      }
      matrix(r, c) = v;
    }
  }
  return matrix;
}

void MatrixToRows(const MatrixXd& matrix,
                  google::protobuf::RepeatedPtrField<v1::Row>* rows) {
  for (Eigen::Index r = 0; r < matrix.rows(); ++r) {
    v1::Row* row = rows->Add();
    row->mutable_values()->Reserve(static_cast<int>(matrix.cols()));
    for (Eigen::Index c = 0; c < matrix.cols(); ++c)
      row->add_values(matrix(r, c));
  }
}

void VehicleToProto(const VehicleGeometry& v, v1::VehicleGeometry* proto) {
  proto->set_width(v.width);
  proto->set_dist_axle_rear(v.dist_axle_rear);
  proto->set_dist_axle_front(v.dist_axle_front);
  proto->set_sensor_range(v.sensor_range);
  proto->set_right_sensors(v.right_sensors);
  proto->set_left_sensors(v.left_sensors);
  proto->set_front_sensors(v.front_sensors);
  proto->set_rear_sensors(v.rear_sensors);
}

void DynamicsToProto(const DynamicsOptions& d, v1::DynamicsOptions* proto) {
  proto->set_dist_per_interval(d.dist_per_interval);
  proto->set_steering(d.steering == SteeringModel::kSeed
                          ? v1::STEERING_MODEL_SEED
                          : v1::STEERING_MODEL_ACKERMANN);
  proto->set_steer_scale(d.steer_scale);
  proto->set_wheelbase(d.wheelbase);
  proto->set_max_steer(d.max_steer);
  proto->set_vehicle_width(d.vehicle_width);
}

void EnvironmentToProto(const Environment& environment, double wall_thickness,
                        v1::Environment* proto) {
  proto->set_name(environment.name);
  proto->set_wall_thickness(wall_thickness);
  for (const Wall& wall : environment.walls) {
    v1::Wall* w = proto->add_walls();
    w->mutable_normal()->set_x(wall.normal.x);
    w->mutable_normal()->set_y(wall.normal.y);
    w->set_offset(wall.offset);
  }
}

void EmulatorSpecToProto(const EmulatorSpec& spec, v1::EmulatorSpec* proto) {
  proto->set_name(spec.name);
  proto->set_kind(spec.kind == EmulatorKind::kSensors
                      ? v1::EMULATOR_KIND_SENSORS
                      : v1::EMULATOR_KIND_DYNAMICS);
  VehicleToProto(spec.vehicle, proto->mutable_vehicle());
  EnvironmentToProto(spec.environment, spec.wall_thickness,
                     proto->mutable_environment());
  proto->set_num_obstacles(spec.num_obstacles);
  auto range = [](const Range& r, v1::Range* p) {
    p->set_lo(r.lo);
    p->set_hi(r.hi);
  };
  range(spec.x, proto->mutable_x());
  range(spec.y, proto->mutable_y());
  range(spec.theta, proto->mutable_theta());
  range(spec.obstacle_x, proto->mutable_obstacle_x());
  range(spec.obstacle_y, proto->mutable_obstacle_y());
  range(spec.obstacle_theta, proto->mutable_obstacle_theta());
  DynamicsToProto(spec.dynamics, proto->mutable_dynamics());
  proto->set_zero_angle_probability(spec.zero_angle_probability);
}

void EncodingToProto(const EmulatorEncoding& encoding,
                     v1::EmulatorEncoding* proto) {
  proto->set_form(encoding.form == EmulatorForm::kPerSensor
                      ? v1::EMULATOR_FORM_PER_SENSOR
                      : v1::EMULATOR_FORM_WHOLE_VEHICLE);
  proto->set_heading_cos_sin(encoding.heading_cos_sin);
  proto->set_relative_obstacles(encoding.relative_obstacles);
  proto->set_straight_flag(encoding.straight_flag);
  proto->set_wall_flags(encoding.wall_flags);
  proto->set_obstacle_flags(encoding.obstacle_flags);
}

void NetworkShapeToProto(const TrainedEmulator& emulator, v1::Model* model) {
  model->set_num_inputs(emulator.num_inputs());
  model->set_num_outputs(emulator.num_outputs());
  model->set_hidden_units(emulator.network().hidden_units);
  model->set_hidden_layers(emulator.network().hidden_layers);
  model->set_network_inputs(emulator.network().num_inputs);
  model->set_network_outputs(emulator.network().num_outputs);
  EncodingToProto(emulator.encoding(), model->mutable_encoding());
}

void PoseToProto(const Pose& pose, v1::Pose* proto) {
  proto->set_x(pose.x);
  proto->set_y(pose.y);
  proto->set_theta(pose.theta);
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
}

void TimeToProto(absl::Time time, google::protobuf::Timestamp* proto) {
  proto->Clear();
  if (time == absl::InfinitePast() || time == absl::InfiniteFuture()) return;
  const int64_t micros = absl::ToUnixMicros(time);
  int64_t seconds = micros / 1000000;
  int64_t rest = micros % 1000000;
  if (rest < 0) {
    rest += 1000000;
    --seconds;
  }
  proto->set_seconds(seconds);
  proto->set_nanos(static_cast<int32_t>(rest * 1000));
}

absl::Time TimeFromProto(const google::protobuf::Timestamp& proto) {
  if (proto.seconds() == 0 && proto.nanos() == 0) return absl::InfinitePast();
  return absl::FromUnixSeconds(proto.seconds()) +
         absl::Nanoseconds(proto.nanos());
}

absl::StatusOr<v1::Job> JobToProto(const JobRecord& job) {
  v1::Job proto;
  proto.set_id(job.id);
  proto.set_display_name(job.display_name);
  proto.set_state(job.state);
  if (!proto.mutable_request()->ParseFromString(job.request)) {
    return absl::DataLossError(
        absl::StrCat("job ", job.id, ": corrupt request"));
  }
  TimeToProto(job.create_time, proto.mutable_create_time());
  if (job.start_time != absl::InfinitePast()) {
    TimeToProto(job.start_time, proto.mutable_start_time());
  } else {
    proto.clear_start_time();
  }
  if (job.end_time != absl::InfinitePast()) {
    TimeToProto(job.end_time, proto.mutable_end_time());
  } else {
    proto.clear_end_time();
  }
  proto.set_error(job.error);
  proto.set_cycles(job.cycles);
  proto.set_train_rms_pct(job.train_rms_pct);
  proto.set_test_rms_pct(job.test_rms_pct);
  proto.set_model_id(job.model_id);
  proto.set_stop_reason(job.stop_reason);
  proto.set_elapsed_seconds(job.elapsed_seconds);
  return proto;
}

absl::StatusOr<v1::Model> ModelToProto(const ModelRecord& model) {
  v1::Model proto;
  if (!proto.ParseFromString(model.metadata)) {
    return absl::DataLossError(
        absl::StrCat("model ", model.id, ": corrupt metadata"));
  }
  proto.set_id(model.id);
  proto.set_job_id(model.job_id);
  TimeToProto(model.create_time, proto.mutable_create_time());
  return proto;
}

std::string CursorToPageToken(absl::Time time, absl::string_view id) {
  return absl::StrCat(absl::ToUnixMicros(time), "/", id);
}

absl::StatusOr<ListCursor> CursorFromPageToken(absl::string_view token,
                                               absl::string_view path) {
  ListCursor cursor;
  if (token.empty()) return cursor;
  std::pair<absl::string_view, absl::string_view> parts =
      absl::StrSplit(token, absl::MaxSplits('/', 1));
  int64_t micros = 0;
  if (!absl::SimpleAtoi(parts.first, &micros) || parts.second.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": not a page token, got \"", token, "\""));
  }
  cursor.create_time = absl::FromUnixMicros(micros);
  cursor.id = std::string(parts.second);
  return cursor;
}

}  // namespace roboemu::server

#include "api/world_conversions.h"

#include <cmath>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "api/field_checks.h"
#include "api/text_fields.h"
#include "core/base/status_macros.h"

namespace roboemu::api {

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
          absl::StrCat(FieldPath(path, "steering"), ": unknown value ",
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
  RETURN_IF_ERROR(CheckTextFields(proto, path));
  if (proto.walls_size() > kMaxWalls) {
    return absl::InvalidArgumentError(
        absl::StrCat(FieldPath(path, "walls"), ": at most ", kMaxWalls,
                     ", got ", proto.walls_size()));
  }
  Environment env;
  if (proto.walls_size() > 0) {
    env.name = proto.name().empty() ? "custom" : proto.name();
    for (int i = 0; i < proto.walls_size(); ++i) {
      const v1::Wall& wall = proto.walls(i);
      const double norm = std::hypot(wall.normal().x(), wall.normal().y());
      if (std::abs(norm - 1.0) > 1e-9) {
        return absl::InvalidArgumentError(
            absl::StrCat(FieldPath(path, absl::StrCat("walls[", i, "].normal")),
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
      return absl::InvalidArgumentError(
          absl::StrCat(FieldPath(path, "wall_thickness"),
                       ": must be >= 0, got ", thickness));
    }
    absl::StatusOr<Environment> named = NamedEnvironment(
        proto.name().empty() ? "straight" : proto.name(), thickness);
    if (!named.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat(FieldPath(path, "name"), ": must be one of ",
                       absl::StrJoin(NamedEnvironmentNames(), ", "),
                       " or walls given, got \"", proto.name(), "\""));
    }
    env = *std::move(named);
  }
  RETURN_IF_ERROR(RenameField(ValidateEnvironment(env), "environment", path));
  return env;
}

absl::StatusOr<EmulatorSpec> EmulatorSpecFromProto(
    const v1::EmulatorSpec& proto, absl::string_view path) {
  RETURN_IF_ERROR(CheckFinite(proto, path));
  RETURN_IF_ERROR(CheckTextFields(proto, path));
  const std::string base_name = proto.base().empty() ? "en1" : proto.base();
  absl::StatusOr<EmulatorSpec> base = StandardEmulatorSpec(base_name);
  if (!base.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat(FieldPath(path, "base"), ": must be one of ",
                     absl::StrJoin(StandardEmulatorNames(), ", "), ", got \"",
                     base_name, "\""));
  }
  EmulatorSpec spec = *std::move(base);
  if (!proto.name().empty()) spec.name = proto.name();
  ASSIGN_OR_RETURN(spec.vehicle, VehicleFromProto(proto.vehicle(), spec.vehicle,
                                                  FieldPath(path, "vehicle")));
  if (proto.has_environment()) {
    ASSIGN_OR_RETURN(spec.environment,
                     EnvironmentFromProto(proto.environment(),
                                          FieldPath(path, "environment")));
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
                                     FieldPath(path, "dynamics")));
  if (proto.has_zero_angle_probability()) {
    spec.zero_angle_probability = proto.zero_angle_probability();
  }
  absl::Status status = ValidateEmulatorSpec(spec);
  status = RenameField(status, "emulator", path);
  status = RenameField(status, "vehicle", FieldPath(path, "vehicle"));
  status = RenameField(status, "dynamics", FieldPath(path, "dynamics"));
  status = RenameField(status, "environment", FieldPath(path, "environment"));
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
  proto->set_kind(EmulatorKindToProto(spec.kind));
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

void PoseToProto(const Pose& pose, v1::Pose* proto) {
  proto->set_x(pose.x);
  proto->set_y(pose.y);
  proto->set_theta(pose.theta);
}

v1::EmulatorKind EmulatorKindToProto(EmulatorKind kind) {
  return kind == EmulatorKind::kSensors ? v1::EMULATOR_KIND_SENSORS
                                        : v1::EMULATOR_KIND_DYNAMICS;
}

}  // namespace roboemu::api

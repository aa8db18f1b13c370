#include "client/model_flags.h"

#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"

namespace roboemu::client {

void AddGeometryFlags(CLI::App* app, ModelFlags* f) {
  VehicleGeometry& v = f->vehicle;
  app->add_option("--vehicle-width", v.width, "vehicle width W (m)")
      ->capture_default_str();
  app->add_option("--dist-axle-rear", v.dist_axle_rear,
                  "front axle to rear bumper (m)")
      ->capture_default_str();
  app->add_option("--dist-axle-front", v.dist_axle_front,
                  "front axle to front bumper (m)")
      ->capture_default_str();
  app->add_option("--sensor-range", v.sensor_range, "sensor range R (m)")
      ->capture_default_str();
  app->add_option("--wall-thickness", f->wall_thickness,
                  "wall thickness WT (m)")
      ->capture_default_str();
  app->add_option("--right-sensors", v.right_sensors, "sensors on the right")
      ->capture_default_str();
  app->add_option("--left-sensors", v.left_sensors, "sensors on the left")
      ->capture_default_str();
  app->add_option("--front-sensors", v.front_sensors, "sensors at the front")
      ->capture_default_str();
  app->add_option("--rear-sensors", v.rear_sensors, "sensors at the rear")
      ->capture_default_str();
}

void AddDynamicsFlags(CLI::App* app, ModelFlags* f) {
  DynamicsOptions& d = f->dynamics;
  if (app->get_option_no_throw("--vehicle-width") == nullptr) {
    app->add_option("--vehicle-width", f->vehicle.width, "vehicle width W (m)")
        ->capture_default_str();
  }
  app->add_option("--dist-per-interval", d.dist_per_interval,
                  "arc length of the front-axle centre per interval (m)")
      ->capture_default_str();
  app->add_option("--steering", f->steering, "steering model")
      ->check(CLI::IsMember({"seed", "ackermann"}))
      ->capture_default_str();
  app->add_option("--steer-scale", d.steer_scale,
                  "seed model: inside-wheel angle / control angle")
      ->capture_default_str();
  app->add_option("--wheelbase", d.wheelbase,
                  "ackermann model: front axle to rear axle (m)")
      ->capture_default_str();
  app->add_option("--max-steer", d.max_steer, "largest control angle (rad)")
      ->capture_default_str();
}

absl::Status ResolveModelFlags(ModelFlags* f) {
  if (f->steering == "seed") {
    f->dynamics.steering = SteeringModel::kSeed;
  } else if (f->steering == "ackermann") {
    f->dynamics.steering = SteeringModel::kAckermann;
  } else {
    return absl::InvalidArgumentError(absl::StrFormat(
        "dynamics.steering: must be seed or ackermann, got \"%s\"",
        f->steering));
  }
  f->dynamics.vehicle_width = f->vehicle.width;
  RETURN_IF_ERROR(ValidateVehicleGeometry(f->vehicle));
  if (!std::isfinite(f->wall_thickness)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("environment.wall_thickness: must be finite, got %g",
                        f->wall_thickness));
  }
  return ValidateDynamicsOptions(f->dynamics);
}

}  // namespace roboemu::client

#include "core/world/vehicle.h"

#include <cmath>

#include "absl/strings/str_format.h"

namespace roboemu {
namespace {

absl::Status CheckPositive(const char* field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("vehicle.%s: must be > 0, got %g", field, value));
  }
  return absl::OkStatus();
}

absl::Status CheckCount(const char* field, int value) {
  if (value < 0 || value > 1000) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "vehicle.%s: must be in [0, 1000], got %d", field, value));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateVehicleGeometry(const VehicleGeometry& g) {
  for (const absl::Status& s :
       {CheckPositive("width", g.width),
        CheckPositive("dist_axle_front", g.dist_axle_front),
        CheckPositive("sensor_range", g.sensor_range),
        CheckCount("right_sensors", g.right_sensors),
        CheckCount("left_sensors", g.left_sensors),
        CheckCount("front_sensors", g.front_sensors),
        CheckCount("rear_sensors", g.rear_sensors)}) {
    if (!s.ok()) return s;
  }
  // The front axle may sit at the rear bumper, never behind it.
  if (!(std::isfinite(g.dist_axle_rear) && g.dist_axle_rear >= 0.0)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "vehicle.dist_axle_rear: must be >= 0, got %g", g.dist_axle_rear));
  }
  if (NumSensors(g) < 1) {
    return absl::InvalidArgumentError(
        "vehicle.right_sensors: the vehicle needs at least one sensor, got 0 "
        "in total");
  }
  return absl::OkStatus();
}

std::vector<Sensor> SensorLayout(const VehicleGeometry& g) {
  std::vector<Sensor> sensors;
  sensors.reserve(NumSensors(g));
  const double length = g.dist_axle_rear + g.dist_axle_front;
  const double half_w = 0.5 * g.width;
  // docs/model.md §2: side sensors from the rear, front/rear sensors from the
  // right.
  auto side = [&](Face face, int count, double v, double dv) {
    const double sep = length / count;
    for (int n = 0; n < count; ++n) {
      sensors.push_back(
          {face, n, {-g.dist_axle_rear + (n + 0.5) * sep, v}, {0.0, dv}});
    }
  };
  auto end = [&](Face face, int count, double u, double du) {
    const double sep = g.width / count;
    for (int k = 0; k < count; ++k) {
      sensors.push_back({face, k, {u, -half_w + (k + 0.5) * sep}, {du, 0.0}});
    }
  };
  side(Face::kRight, g.right_sensors, -half_w, -1.0);
  side(Face::kLeft, g.left_sensors, half_w, 1.0);
  end(Face::kFront, g.front_sensors, g.dist_axle_front, 1.0);
  end(Face::kRear, g.rear_sensors, -g.dist_axle_rear, -1.0);
  return sensors;
}

int NumSensors(const VehicleGeometry& g) {
  return g.right_sensors + g.left_sensors + g.front_sensors + g.rear_sensors;
}

void VehicleCorners(const VehicleGeometry& g, const Pose& pose,
                    Vec2 corners[4]) {
  const double h = 0.5 * g.width;
  corners[0] = BodyToWorld(pose, {-g.dist_axle_rear, -h});
  corners[1] = BodyToWorld(pose, {g.dist_axle_front, -h});
  corners[2] = BodyToWorld(pose, {g.dist_axle_front, h});
  corners[3] = BodyToWorld(pose, {-g.dist_axle_rear, h});
}

}  // namespace roboemu

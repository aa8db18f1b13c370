// Vehicle geometry and the sensor layout of docs/model.md §2.
#ifndef ROBOEMU_CORE_WORLD_VEHICLE_H_
#define ROBOEMU_CORE_WORLD_VEHICLE_H_

#include <vector>

#include "absl/status/status.h"
#include "core/base/geometry.h"

namespace roboemu {

// The rectangle u in [-dist_axle_rear, dist_axle_front], v in [-W/2, W/2]
// (body frame, docs/model.md §2) and its sensors.
struct VehicleGeometry {
  // Vehicle width W.
  double width = 1.0;
  // Front axle to rear bumper.
  double dist_axle_rear = 2.0;
  // Front axle to front bumper.
  double dist_axle_front = 0.5;
  // Sensor range R: readings lie in [-R, R].
  double sensor_range = 3.0;
  // Sensors on each face.
  int right_sensors = 12;
  int left_sensors = 12;
  int front_sensors = 5;
  int rear_sensors = 5;
};

// Returns OK or InvalidArgument naming the field, e.g.
// "vehicle.width: must be > 0, got -1".
absl::Status ValidateVehicleGeometry(const VehicleGeometry& geometry);

enum class Face { kRight, kLeft, kFront, kRear };

// One sensor: a single ray perpendicular to its face, in the body frame.
struct Sensor {
  Face face = Face::kRight;
  int index_on_face = 0;
  Vec2 position;   // body frame
  Vec2 direction;  // unit, body frame
};

// Returns the sensors in the output order of docs/model.md §2: right (from the
// rear), left (from the rear), front (from the right), rear (from the right).
// Side sensors are spaced (dist_axle_rear + dist_axle_front) / count.
std::vector<Sensor> SensorLayout(const VehicleGeometry& geometry);

// Returns the total number of sensors.
int NumSensors(const VehicleGeometry& geometry);

// Returns the four corners of the body rectangle at `pose` (world frame),
// counter-clockwise from the rear-right corner.
void VehicleCorners(const VehicleGeometry& geometry, const Pose& pose,
                    Vec2 corners[4]);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_WORLD_VEHICLE_H_

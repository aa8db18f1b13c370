// The sensor model of docs/model.md §4 (the seed's Table 2.1 made exact).
#ifndef ROBOEMU_CORE_WORLD_SENSORS_H_
#define ROBOEMU_CORE_WORLD_SENSORS_H_

#include <algorithm>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/base/eigen.h"
#include "core/base/geometry.h"
#include "core/world/environment.h"
#include "core/world/vehicle.h"

namespace roboemu {

// The reading of one beam from the readings it gives among the walls alone
// and among the obstructing vehicles alone (docs/model.md §4): the walls'
// when negative (a sensor inside a wall pointing into it, rule 1, comes
// first), else the nearer of the two, so that a sensor inside a vehicle
// reads the vehicles' negative reading. It equals the reading among both
// for every beam but one exactly parallel to a wall it is inside while it
// is inside a vehicle (rule 3 before rule 2 there: a set of measure zero).
// Any linear scaling that maps 0 to 0 and keeps the order may be applied to
// the readings first.
inline double CombineSplitReadings(double walls, double vehicles) {
  return walls < 0 ? walls : std::min(walls, vehicles);
}

// Computes sensor readings of a vehicle among walls and obstructing vehicles
// (each the same rectangle as the main vehicle). Immutable after Create and
// safe for concurrent use from any number of threads.
class SensorModel {
 public:
  // Tolerance of docs/model.md §4.
  static constexpr double kEps = 1e-12;

  // Returns InvalidArgument if the geometry or the environment is invalid.
  static absl::StatusOr<SensorModel> Create(const VehicleGeometry& geometry,
                                            const Environment& environment);

  int num_sensors() const { return static_cast<int>(sensors_.size()); }
  const VehicleGeometry& geometry() const { return geometry_; }
  const Environment& environment() const { return environment_; }
  const std::vector<Sensor>& sensors() const { return sensors_; }

  // Returns the reading of one beam from `p` (world) along unit `u`,
  // docs/model.md §4 rules 1-4 then clamped to [-R, R]. `obstacles` are the
  // poses of the obstructing vehicles (the main vehicle is not among them).
  double ReadBeam(Vec2 p, Vec2 u, absl::Span<const Pose> obstacles) const;

  // Writes the num_sensors() readings of the vehicle at `main` into
  // `readings` (size num_sensors()), in docs/model.md §2 order.
  void ComputeReadings(const Pose& main, absl::Span<const Pose> obstacles,
                       absl::Span<double> readings) const;

  // scenes: (3 + 3N) x S, one scene per column: main pose (x, y, theta), then
  // N obstacle poses. readings: num_sensors() x S. No allocation per reading
  // (N <= kMaxInlineObstacles allocates nothing at all).
  void ComputeReadingsBatch(const Eigen::Ref<const MatrixXd>& scenes,
                            Eigen::Ref<MatrixXd> readings) const;
  // As ComputeReadingsBatch, but each beam read twice: among the walls
  // alone (`walls`) and among the obstructing vehicles alone, as if there
  // were no walls (`vehicles`). CombineSplitReadings of the two is the
  // reading.
  void ComputeSplitReadingsBatch(const Eigen::Ref<const MatrixXd>& scenes,
                                 Eigen::Ref<MatrixXd> walls,
                                 Eigen::Ref<MatrixXd> vehicles) const;

  static constexpr int kMaxInlineObstacles = 16;

 private:
  SensorModel(const VehicleGeometry& geometry, const Environment& environment);

  // The readings of the sensors of the vehicle at `main` among `walls` and
  // the obstructing vehicles whose poses are `obstacles`.
  void ReadSensors(absl::Span<const Wall> walls, const Pose& main,
                   absl::Span<const Pose> obstacles,
                   absl::Span<double> readings) const;

  // Constant after construction.
  VehicleGeometry geometry_;
  Environment environment_;
  std::vector<Sensor> sensors_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_WORLD_SENSORS_H_

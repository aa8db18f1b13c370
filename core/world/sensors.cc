#include "core/world/sensors.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>

#include "core/base/status_macros.h"

namespace roboemu {
namespace {

constexpr double kEps = SensorModel::kEps;
constexpr double kInf = std::numeric_limits<double>::infinity();

// An obstructing vehicle's frame, with its trigonometry computed once per
// scene rather than once per beam.
struct ObstacleFrame {
  Vec2 origin;
  double c = 1.0, s = 0.0;
};

ObstacleFrame MakeFrame(const Pose& pose) {
  return {{pose.x, pose.y}, std::cos(pose.theta), std::sin(pose.theta)};
}

// The body rectangle [u_lo, u_hi] x [v_lo, v_hi].
struct Box {
  double lo[2], hi[2];
};

// Intersects the line p + t d (body frame of the box) with the closed box:
// on return [*t_in, *t_out] is the parameter interval inside it; false when
// the line misses it.
bool ClipLine(const Box& box, const double p[2], const double d[2],
              double* t_in, double* t_out) {
  double lo = -kInf, hi = kInf;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (p[k] < box.lo[k] || p[k] > box.hi[k]) return false;
      continue;
    }
    double t1 = (box.lo[k] - p[k]) / d[k];
    double t2 = (box.hi[k] - p[k]) / d[k];
    if (t1 > t2) std::swap(t1, t2);
    lo = std::max(lo, t1);
    hi = std::min(hi, t2);
  }
  if (lo > hi) return false;
  *t_in = lo;
  *t_out = hi;
  return true;
}

// docs/model.md §4 rules 1-4 and the clamp for one beam.
double ReadBeamImpl(absl::Span<const Wall> walls, const Box& box, double r,
                    Vec2 p, Vec2 u, absl::Span<const ObstacleFrame> obstacles) {
  // Rule 1: in walls and pointing into at least one.
  int walls_in = 0;
  bool parallel_to_one_in = false;
  double rule1 = -1.0;  // largest backward distance; < 0 when none
  for (const Wall& w : walls) {
    const double ap = Dot(w.normal, p);
    const double au = Dot(w.normal, u);
    if (ap < w.offset) {
      ++walls_in;
      if (au < -kEps) {
        rule1 = std::max(rule1, (w.offset - ap) / -au);
      } else if (std::abs(au) <= kEps) {
        parallel_to_one_in = true;
      }
    }
  }
  if (rule1 >= 0.0) return std::max(-r, -rule1);

  // Body-frame coordinates of the sensor and beam for each obstacle.
  // Rule 2: strictly inside an obstructing vehicle.
  double rule2 = -1.0;
  for (const ObstacleFrame& f : obstacles) {
    const Vec2 d = p - f.origin;
    const double pb[2] = {d.x * f.c + d.y * f.s, -d.x * f.s + d.y * f.c};
    if (pb[0] > box.lo[0] && pb[0] < box.hi[0] && pb[1] > box.lo[1] &&
        pb[1] < box.hi[1]) {
      // Backwards along the beam: the exit of p - t u from the box.
      const double back[2] = {-(u.x * f.c + u.y * f.s),
                              -(-u.x * f.s + u.y * f.c)};
      double t_in, t_out;
      if (ClipLine(box, pb, back, &t_in, &t_out)) {
        rule2 = std::max(rule2, t_out);
      }
    }
  }
  if (rule2 >= 0.0) return std::max(-r, -rule2);

  // Rule 3: the seed's special case.
  if (walls_in >= 2 && parallel_to_one_in) return -r;

  // Rule 4: the nearest crossing into an obstacle.
  double best = r;
  for (const Wall& w : walls) {
    const double ap = Dot(w.normal, p);
    const double au = Dot(w.normal, u);
    if (ap >= w.offset && au < -kEps) {
      best = std::min(best, (ap - w.offset) / -au);
    }
  }
  for (const ObstacleFrame& f : obstacles) {
    const Vec2 d = p - f.origin;
    const double pb[2] = {d.x * f.c + d.y * f.s, -d.x * f.s + d.y * f.c};
    const double ub[2] = {u.x * f.c + u.y * f.s, -u.x * f.s + u.y * f.c};
    double t_in, t_out;
    // p is not strictly inside (rule 2), so t_in >= 0 is the crossing from
    // outside to inside; the closed box makes a corner count.
    if (ClipLine(box, pb, ub, &t_in, &t_out) && t_in >= 0.0) {
      best = std::min(best, t_in);
    }
  }
  // A sensor on a side pointing in can meet it at t = -0.0; report +0.
  if (best == 0.0) best = 0.0;
  return std::min(r, std::max(-r, best));
}

// The frames of a scene's obstructing vehicles; up to kMaxInlineObstacles
// without touching the heap.
class ObstacleFrames {
 public:
  explicit ObstacleFrames(absl::Span<const Pose> obstacles)
      : size_(obstacles.size()) {
    ObstacleFrame* frames = inline_.data();
    if (size_ > inline_.size()) {
      heap_.resize(size_);
      frames = heap_.data();
    }
    for (size_t i = 0; i < size_; ++i) frames[i] = MakeFrame(obstacles[i]);
  }
  absl::Span<const ObstacleFrame> span() const {
    return absl::MakeConstSpan(heap_.empty() ? inline_.data() : heap_.data(),
                               size_);
  }

 private:
  std::array<ObstacleFrame, SensorModel::kMaxInlineObstacles> inline_;
  std::vector<ObstacleFrame> heap_;
  size_t size_;
};

// Calls visit(s, main, obstacles, column) for each scene s, a column of
// `scenes` ((3 + 3N) x S: the main pose, then N obstacle poses), with one
// buffer for the whole batch: `column` has room for num_sensors readings.
template <typename Visit>
void ForEachScene(const Eigen::Ref<const MatrixXd>& scenes, int num_sensors,
                  Visit visit) {
  assert(scenes.rows() >= 3 && (scenes.rows() - 3) % 3 == 0);
  const int num_obstacles = static_cast<int>((scenes.rows() - 3) / 3);
  std::vector<Pose> obstacles(num_obstacles);
  std::vector<double> column(num_sensors);
  for (Eigen::Index s = 0; s < scenes.cols(); ++s) {
    const Pose main{scenes(0, s), scenes(1, s), scenes(2, s)};
    for (int k = 0; k < num_obstacles; ++k) {
      obstacles[k] = {scenes(3 + 3 * k, s), scenes(4 + 3 * k, s),
                      scenes(5 + 3 * k, s)};
    }
    visit(s, main, absl::MakeConstSpan(obstacles), absl::MakeSpan(column));
  }
}

Box BodyBox(const VehicleGeometry& g) {
  return {{-g.dist_axle_rear, -0.5 * g.width},
          {g.dist_axle_front, 0.5 * g.width}};
}

}  // namespace

SensorModel::SensorModel(const VehicleGeometry& geometry,
                         const Environment& environment)
    : geometry_(geometry),
      environment_(environment),
      sensors_(SensorLayout(geometry)) {}

absl::StatusOr<SensorModel> SensorModel::Create(
    const VehicleGeometry& geometry, const Environment& environment) {
  RETURN_IF_ERROR(ValidateVehicleGeometry(geometry));
  RETURN_IF_ERROR(ValidateEnvironment(environment));
  return SensorModel(geometry, environment);
}

double SensorModel::ReadBeam(Vec2 p, Vec2 u,
                             absl::Span<const Pose> obstacles) const {
  const ObstacleFrames frames(obstacles);
  return ReadBeamImpl(environment_.walls, BodyBox(geometry_),
                      geometry_.sensor_range, p, u, frames.span());
}

void SensorModel::ComputeReadings(const Pose& main,
                                  absl::Span<const Pose> obstacles,
                                  absl::Span<double> readings) const {
  ReadSensors(environment_.walls, main, obstacles, readings);
}

void SensorModel::ReadSensors(absl::Span<const Wall> walls, const Pose& main,
                              absl::Span<const Pose> obstacles,
                              absl::Span<double> readings) const {
  const ObstacleFrames frames(obstacles);
  const auto span = frames.span();
  const Box box = BodyBox(geometry_);
  const ObstacleFrame m = MakeFrame(main);
  for (size_t i = 0; i < sensors_.size() && i < readings.size(); ++i) {
    const Sensor& sensor = sensors_[i];
    const Vec2 p{main.x + sensor.position.x * m.c - sensor.position.y * m.s,
                 main.y + sensor.position.x * m.s + sensor.position.y * m.c};
    const Vec2 u{sensor.direction.x * m.c - sensor.direction.y * m.s,
                 sensor.direction.x * m.s + sensor.direction.y * m.c};
    readings[i] = ReadBeamImpl(walls, box, geometry_.sensor_range, p, u, span);
  }
}

void SensorModel::ComputeReadingsBatch(const Eigen::Ref<const MatrixXd>& scenes,
                                       Eigen::Ref<MatrixXd> readings) const {
  assert(readings.rows() == num_sensors() && readings.cols() == scenes.cols());
  ForEachScene(
      scenes, num_sensors(),
      [&](Eigen::Index s, const Pose& main, absl::Span<const Pose> obstacles,
          absl::Span<double> column) {
        ReadSensors(environment_.walls, main, obstacles, column);
        readings.col(s) = Eigen::Map<const VectorXd>(
            column.data(), static_cast<Eigen::Index>(column.size()));
      });
}

void SensorModel::ComputeSplitReadingsBatch(
    const Eigen::Ref<const MatrixXd>& scenes, Eigen::Ref<MatrixXd> walls,
    Eigen::Ref<MatrixXd> vehicles) const {
  assert(walls.rows() == num_sensors() && walls.cols() == scenes.cols());
  assert(vehicles.rows() == num_sensors() && vehicles.cols() == scenes.cols());
  ForEachScene(
      scenes, num_sensors(),
      [&](Eigen::Index s, const Pose& main, absl::Span<const Pose> obstacles,
          absl::Span<double> column) {
        const int n = static_cast<int>(column.size());
        ReadSensors(environment_.walls, main, {}, column);
        walls.col(s) = Eigen::Map<const VectorXd>(column.data(), n);
        ReadSensors({}, main, obstacles, column);
        vehicles.col(s) = Eigen::Map<const VectorXd>(column.data(), n);
      });
}

}  // namespace roboemu

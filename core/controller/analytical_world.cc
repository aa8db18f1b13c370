#include "core/controller/analytical_world.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"

namespace roboemu {
namespace {

constexpr int kMaxVehicles = SensorModel::kMaxInlineObstacles + 1;

// Returns the derivative from a value and its neighbours a step below and
// above, skipping a side that jumps.
double OneSidedIfJump(double below, double at, double above, double step,
                      double jump) {
  const bool up_jumps = std::abs(above - at) > jump;
  const bool down_jumps = std::abs(at - below) > jump;
  if (up_jumps && down_jumps) return 0.0;
  if (up_jumps) return (at - below) / step;
  if (down_jumps) return (above - at) / step;
  return (above - below) / (2.0 * step);
}

double& Coordinate(Pose& pose, int c) {
  return c == 0 ? pose.x : (c == 1 ? pose.y : pose.theta);
}

}  // namespace

AnalyticalWorld::AnalyticalWorld(SensorModel sensors,
                                 const DynamicsOptions& dynamics,
                                 const AnalyticalWorldOptions& options)
    : sensors_(std::move(sensors)), dynamics_(dynamics), options_(options) {}

absl::StatusOr<AnalyticalWorld> AnalyticalWorld::Create(
    const Task& task, const AnalyticalWorldOptions& options) {
  RETURN_IF_ERROR(ValidateTask(task));
  if (!(options.step > 0.0 && options.jump > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("analytical_world.step, jump: must be > 0, got %g, %g",
                        options.step, options.jump));
  }
  ASSIGN_OR_RETURN(SensorModel sensors,
                   SensorModel::Create(task.vehicle, task.environment));
  return AnalyticalWorld(std::move(sensors), task.dynamics, options);
}

void AnalyticalWorld::Read(absl::Span<const Pose> scene, int index,
                           double* out) const {
  Pose obstacles[kMaxVehicles];
  int count = 0;
  for (int j = 0; j < static_cast<int>(scene.size()); ++j) {
    if (j != index) obstacles[count++] = scene[j];
  }
  sensors_.ComputeReadings(scene[index], absl::MakeConstSpan(obstacles, count),
                           absl::MakeSpan(out, sensors_.num_sensors()));
}

absl::Status AnalyticalWorld::Readings(absl::Span<const Pose> poses,
                                       int vehicles, MatrixXd* readings,
                                       std::vector<MatrixXd>* jacobians) const {
  if (vehicles < 1 || vehicles > kMaxVehicles || poses.size() % vehicles != 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "analytical_world.vehicles: must be in [1, %d] and divide %d poses, "
        "got %d",
        kMaxVehicles, poses.size(), vehicles));
  }
  const int n = sensors_.num_sensors();
  const int columns = static_cast<int>(poses.size());
  readings->resize(n, columns);
  if (jacobians != nullptr) jacobians->resize(columns);
  const double h = options_.step;
  VectorXd below(n), above(n);
  Pose scene[kMaxVehicles];
  for (int col = 0; col < columns; ++col) {
    const int first = col - col % vehicles;
    const int index = col % vehicles;
    for (int j = 0; j < vehicles; ++j) scene[j] = poses[first + j];
    const absl::Span<const Pose> view(scene, vehicles);
    Read(view, index, readings->col(col).data());
    if (jacobians == nullptr) continue;
    MatrixXd& jac = (*jacobians)[col];
    jac.resize(n, 3 * vehicles);
    for (int c = 0; c < 3 * vehicles; ++c) {
      double& coordinate = Coordinate(scene[c / 3], c % 3);
      const double saved = coordinate;
      coordinate = saved - h;
      Read(view, index, below.data());
      coordinate = saved + h;
      Read(view, index, above.data());
      coordinate = saved;
      for (int i = 0; i < n; ++i) {
        jac(i, c) = OneSidedIfJump(below(i), (*readings)(i, col), above(i), h,
                                   options_.jump);
      }
    }
  }
  return absl::OkStatus();
}

absl::Status AnalyticalWorld::Movements(absl::Span<const Control> controls,
                                        MatrixXd* movements,
                                        MatrixXd* d_angle) const {
  const int count = static_cast<int>(controls.size());
  movements->resize(3, count);
  d_angle->resize(3, count);
  const double h = options_.step;
  // Writes scale * (M(a) - M(b)) into `out`; M(b) is skipped when b is null.
  auto difference = [this](const Control& a, const Control* b, double scale,
                           double* out) {
    const Movement m = ComputeMovement(dynamics_, a);
    const Movement o =
        b == nullptr ? Movement() : ComputeMovement(dynamics_, *b);
    out[0] = scale * (m.forward - o.forward);
    out[1] = scale * (m.left - o.left);
    out[2] = scale * (m.dtheta - o.dtheta);
  };
  for (int j = 0; j < count; ++j) {
    const Control& c = controls[j];
    RETURN_IF_ERROR(ValidateControl(dynamics_, c));
    difference(c, nullptr, 1.0, movements->col(j).data());
    if (c.go == 0 || c.angle < kStraightAngleThreshold) {
      d_angle->col(j).setZero();
      continue;
    }
    Control up = c, down = c;
    up.angle += h;
    down.angle -= h;
    if (down.angle < kStraightAngleThreshold) {
      difference(up, &c, 1.0 / h, d_angle->col(j).data());
    } else {
      difference(up, &down, 0.5 / h, d_angle->col(j).data());
    }
  }
  return absl::OkStatus();
}

}  // namespace roboemu

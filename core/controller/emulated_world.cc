#include "core/controller/emulated_world.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"

namespace roboemu {
namespace {

absl::Status Mismatch(const char* field, const std::string& detail) {
  return absl::InvalidArgumentError(
      absl::StrFormat("emulated_world.%s: %s", field, detail));
}

// A value clamped into [r.lo, r.hi] and its derivative (0 outside).
struct Clamped {
  double value;
  double slope;
};
Clamped Clamp(double v, const Range& r) {
  if (v < r.lo) return {r.lo, 0.0};
  if (v > r.hi) return {r.hi, 0.0};
  return {v, 1.0};
}

bool SameWalls(const Environment& a, const Environment& b) {
  if (a.walls.size() != b.walls.size()) return false;
  for (size_t i = 0; i < a.walls.size(); ++i) {
    const Wall& p = a.walls[i];
    const Wall& q = b.walls[i];
    if (std::abs(p.normal.x - q.normal.x) > 1e-12 ||
        std::abs(p.normal.y - q.normal.y) > 1e-12 ||
        std::abs(p.offset - q.offset) > 1e-12) {
      return false;
    }
  }
  return true;
}

}  // namespace

EmulatedWorld::EmulatedWorld(std::shared_ptr<const TrainedEmulator> sensors,
                             std::shared_ptr<const TrainedEmulator> dynamics,
                             std::optional<AnalyticalWorld> analytical,
                             int vehicles, bool slide_along_x)
    : sensors_(std::move(sensors)),
      dynamics_(std::move(dynamics)),
      analytical_(std::move(analytical)),
      slide_along_x_(slide_along_x),
      vehicles_(vehicles) {
  if (sensors_ == nullptr) return;
  const EmulatorSpec& s = sensors_->spec();
  const double mid = 0.5 * (s.x.lo + s.x.hi);
  max_offset_ = 2.0 * std::min({s.x.hi - mid, mid - s.x.lo,
                                s.obstacle_x.hi - mid, mid - s.obstacle_x.lo});
}

absl::StatusOr<EmulatedWorld> EmulatedWorld::Create(
    const Task& task, std::shared_ptr<const TrainedEmulator> sensors,
    std::shared_ptr<const TrainedEmulator> dynamics) {
  RETURN_IF_ERROR(ValidateTask(task));
  if (dynamics != nullptr && dynamics->spec().kind != EmulatorKind::kDynamics) {
    return Mismatch("dynamics", "must be a dynamics emulator");
  }
  const int vehicles = static_cast<int>(task.vehicles.size());
  std::optional<AnalyticalWorld> analytical;
  if (sensors == nullptr || dynamics == nullptr) {
    ASSIGN_OR_RETURN(analytical,
                     AnalyticalWorld::Create(task, AnalyticalWorldOptions()));
  }
  if (sensors == nullptr) {
    return EmulatedWorld(nullptr, std::move(dynamics), std::move(analytical),
                         vehicles, false);
  }
  if (sensors->spec().kind != EmulatorKind::kSensors) {
    return Mismatch("sensors", "must be a sensors emulator");
  }
  const EmulatorSpec& s = sensors->spec();
  if (vehicles > 2 || s.num_obstacles != vehicles - 1) {
    return Mismatch("sensors",
                    absl::StrFormat("must have %d obstructing vehicles for a "
                                    "task of %d (at most 2), got %d",
                                    vehicles - 1, vehicles, s.num_obstacles));
  }
  if (sensors->num_outputs() != NumSensors(task.vehicle)) {
    return Mismatch("sensors", absl::StrFormat("must read %d sensors, got %d",
                                               NumSensors(task.vehicle),
                                               sensors->num_outputs()));
  }
  if (!SameWalls(s.environment, task.environment)) {
    return Mismatch("sensors", "must be trained in the task's walls");
  }
  bool slide = true;
  for (const Wall& w : task.environment.walls) slide = slide && w.normal.x == 0;
  const double mid = 0.5 * (s.x.lo + s.x.hi);
  if (slide && vehicles == 2 &&
      !(s.obstacle_x.lo < mid && mid < s.obstacle_x.hi)) {
    return Mismatch("sensors",
                    "obstacle_x must contain the middle of the x range");
  }
  return EmulatedWorld(std::move(sensors), std::move(dynamics),
                       std::move(analytical), vehicles, slide);
}

absl::Status EmulatedWorld::Readings(absl::Span<const Pose> poses, int vehicles,
                                     MatrixXd* readings,
                                     std::vector<MatrixXd>* jacobians) const {
  if (sensors_ == nullptr) {
    return analytical_->Readings(poses, vehicles, readings, jacobians);
  }
  if (vehicles != vehicles_ || poses.size() % vehicles != 0) {
    return Mismatch("vehicles",
                    absl::StrFormat("must be %d and divide %d poses, got %d",
                                    vehicles_, poses.size(), vehicles));
  }
  const EmulatorSpec& s = sensors_->spec();
  const int columns = static_cast<int>(poses.size());
  const int width = 3 * vehicles;
  // inputs.row(col): the query; d_query[col]: d query / d scene coordinate
  // (vehicle `index` own pose first in the query, the other's after it).
  MatrixXd inputs(columns, width);
  std::vector<MatrixXd> d_query(columns, MatrixXd::Zero(width, width));
  const double mid = 0.5 * (s.x.lo + s.x.hi);
  for (int col = 0; col < columns; ++col) {
    const int first = col - col % vehicles;
    const int index = col % vehicles;
    MatrixXd& d = d_query[col];
    for (int q = 0; q < vehicles; ++q) {
      // Query slot q holds scene vehicle j: the main one, then the other.
      const int j = q == 0 ? index : 1 - index;
      const Pose& p = poses[first + j];
      const Clamped y = Clamp(p.y, q == 0 ? s.y : s.obstacle_y);
      inputs(col, 3 * q + 1) = y.value;
      d(3 * q + 1, 3 * j + 1) = y.slope;
      inputs(col, 3 * q + 2) = p.theta;
      d(3 * q + 2, 3 * j + 2) = 1.0;
      if (!slide_along_x_) {
        const Clamped x = Clamp(p.x, q == 0 ? s.x : s.obstacle_x);
        inputs(col, 3 * q) = x.value;
        d(3 * q, 3 * j) = x.slope;
      }
    }
    if (slide_along_x_ && vehicles == 1) {
      inputs(col, 0) = mid;
    } else if (slide_along_x_) {
      const int other = 1 - index;
      const double dx = poses[first + other].x - poses[first + index].x;
      const Clamped c = Clamp(dx, {-max_offset_, max_offset_});
      inputs(col, 0) = mid - 0.5 * c.value;
      inputs(col, 3) = mid + 0.5 * c.value;
      // d dx / d x_other = 1, d dx / d x_main = -1.
      d(0, 3 * other) = -0.5 * c.slope;
      d(0, 3 * index) = 0.5 * c.slope;
      d(3, 3 * other) = 0.5 * c.slope;
      d(3, 3 * index) = -0.5 * c.slope;
    }
  }
  MatrixXd outputs;
  std::vector<MatrixXd> query_jacobians;
  RETURN_IF_ERROR(sensors_->Query(
      inputs, &outputs, jacobians == nullptr ? nullptr : &query_jacobians));
  *readings = outputs.transpose();
  if (jacobians == nullptr) return absl::OkStatus();
  jacobians->resize(columns);
  for (int col = 0; col < columns; ++col) {
    (*jacobians)[col].noalias() = query_jacobians[col] * d_query[col];
  }
  return absl::OkStatus();
}

absl::Status EmulatedWorld::Movements(absl::Span<const Control> controls,
                                      MatrixXd* movements,
                                      MatrixXd* d_angle) const {
  if (dynamics_ == nullptr) {
    return analytical_->Movements(controls, movements, d_angle);
  }
  const int count = static_cast<int>(controls.size());
  MatrixXd inputs(count, 3);
  for (int j = 0; j < count; ++j) {
    inputs(j, 0) = controls[j].go;
    inputs(j, 1) = controls[j].turn;
    inputs(j, 2) = controls[j].angle;
  }
  MatrixXd outputs;
  std::vector<MatrixXd> jacobians;
  RETURN_IF_ERROR(dynamics_->Query(inputs, &outputs, &jacobians));
  *movements = outputs.transpose();
  d_angle->resize(3, count);
  for (int j = 0; j < count; ++j) d_angle->col(j) = jacobians[j].col(2);
  return absl::OkStatus();
}

}  // namespace roboemu

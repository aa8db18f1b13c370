#include "core/emulator/encoding.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/base/geometry.h"
#include "core/base/status_macros.h"
#include "core/world/dynamics.h"
#include "core/world/sensors.h"

namespace roboemu {
namespace {

// Corner sides of the beam, then the sensor's side of each body side.
constexpr int kFlagsPerObstacle = 8;

absl::Status Invalid(absl::string_view field, absl::string_view why) {
  return absl::InvalidArgumentError(
      absl::StrCat("encoding.", field, ": ", why));
}

// WrapAngle, leaving angles already in [-pi, pi) bit-exact (WrapAngle's
// fmod may round them), so the seed's encoding reproduces InputScaling.
double Wrap(double angle) {
  return angle >= -kPi && angle < kPi ? angle : WrapAngle(angle);
}

// The largest |a - b| for a in `a`, b in `b`.
double MaxGap(const Range& a, const Range& b) {
  return std::max(std::abs(a.hi - b.lo), std::abs(a.lo - b.hi));
}

// Appends the scaling range of one feature.
struct RangeList {
  std::vector<double> lo, hi;
  void Add(double l, double h) {
    lo.push_back(l);
    hi.push_back(h);
  }
  void AddUnit() { Add(-1.0, 1.0); }
};

// One column's raw features and, when wanted, their derivatives with respect
// to the physical inputs, written feature by feature.
class ColumnWriter {
 public:
  ColumnWriter(double* raw, MatrixXd* jacobian)
      : raw_(raw), jacobian_(jacobian) {
    if (jacobian_ != nullptr) jacobian_->setZero();
  }
  // Adds feature value `v` with partials d v / d input[index].
  void Add(double v, std::initializer_list<std::pair<int, double>> partials) {
    raw_[next_] = v;
    if (jacobian_ != nullptr) {
      for (const auto& [index, d] : partials) (*jacobian_)(next_, index) += d;
    }
    ++next_;
  }
  // A heading at input `index` (value `angle`, plus a constant `offset`):
  // linear (wrapped) or as cos, sin.
  void AddHeading(double angle, double offset, int index, bool cos_sin) {
    const double a = angle + offset;
    if (cos_sin) {
      Add(std::cos(a), {{index, -std::sin(a)}});
      Add(std::sin(a), {{index, std::cos(a)}});
    } else {
      Add(Wrap(a), {{index, 1.0}});
    }
  }

 private:
  double* raw_;
  MatrixXd* jacobian_;
  int next_ = 0;
};

}  // namespace

bool operator==(const EmulatorEncoding& a, const EmulatorEncoding& b) {
  return a.form == b.form && a.heading_cos_sin == b.heading_cos_sin &&
         a.relative_obstacles == b.relative_obstacles &&
         a.straight_flag == b.straight_flag && a.wall_flags == b.wall_flags &&
         a.obstacle_flags == b.obstacle_flags;
}

bool IsSeedEncoding(const EmulatorEncoding& encoding) {
  return encoding == EmulatorEncoding{};
}

bool IsPerSensorForm(EmulatorForm form) {
  return form == EmulatorForm::kPerSensor ||
         form == EmulatorForm::kPerSensorSplit;
}

const char* EmulatorFormName(EmulatorForm form) {
  switch (form) {
    case EmulatorForm::kPerSensor:
      return "per_sensor";
    case EmulatorForm::kPerSensorSplit:
      return "per_sensor_split";
    default:
      return "whole_vehicle";
  }
}

std::string DescribeEncoding(const EmulatorEncoding& e) {
  if (IsSeedEncoding(e)) return "seed encoding";
  std::vector<std::string> parts;
  switch (e.form) {
    case EmulatorForm::kPerSensor:
      parts.push_back("per-sensor");
      break;
    case EmulatorForm::kPerSensorSplit:
      parts.push_back("per-sensor split walls/vehicles");
      break;
    default:
      parts.push_back("whole-vehicle");
  }
  if (e.heading_cos_sin) parts.push_back("cos/sin headings");
  if (e.relative_obstacles) parts.push_back("relative obstacles");
  if (e.straight_flag) parts.push_back("straight flag");
  if (e.wall_flags) parts.push_back("wall flags");
  if (e.obstacle_flags) parts.push_back("obstacle flags");
  return absl::StrJoin(parts, ", ");
}

absl::Status ValidateEncoding(const EmulatorSpec& spec,
                              const EmulatorEncoding& e) {
  if (e.form != EmulatorForm::kWholeVehicle && !IsPerSensorForm(e.form)) {
    return Invalid("form",
                   absl::StrCat("unknown value ", static_cast<int>(e.form)));
  }
  if (spec.kind == EmulatorKind::kDynamics) {
    if (e.form != EmulatorForm::kWholeVehicle) {
      return Invalid("form", absl::StrCat(EmulatorFormName(e.form),
                                          " is only for sensors emulators"));
    }
    if (e.heading_cos_sin) {
      return Invalid("heading_cos_sin", "only for sensors emulators");
    }
    if (e.relative_obstacles) {
      return Invalid("relative_obstacles", "only for sensors emulators");
    }
    if (e.wall_flags) {
      return Invalid("wall_flags", "only for sensors emulators");
    }
    if (e.obstacle_flags) {
      return Invalid("obstacle_flags", "only for sensors emulators");
    }
  } else if (e.straight_flag) {
    return Invalid("straight_flag", "only for dynamics emulators");
  } else if (e.form == EmulatorForm::kPerSensorSplit &&
             spec.num_obstacles == 0) {
    return Invalid("form",
                   "per_sensor_split needs obstructing vehicles, the spec has "
                   "none");
  } else if (e.wall_flags && !IsPerSensorForm(e.form)) {
    return Invalid("wall_flags", "needs form per_sensor (one beam per column)");
  } else if (e.obstacle_flags && !IsPerSensorForm(e.form)) {
    return Invalid("obstacle_flags",
                   "needs form per_sensor (one beam per column)");
  } else if (e.obstacle_flags && spec.num_obstacles == 0) {
    return Invalid("obstacle_flags", "the spec has no obstructing vehicles");
  }
  return absl::OkStatus();
}

FeatureEncoder::FeatureEncoder(const EmulatorSpec& spec,
                               const EmulatorEncoding& encoding,
                               std::vector<Sensor> sensors,
                               LinearScaling scaling)
    : spec_(spec),
      encoding_(encoding),
      sensors_(std::move(sensors)),
      scaling_(std::move(scaling)),
      num_inputs_(NumInputs(spec)),
      num_network_outputs_(encoding.form == EmulatorForm::kPerSensorSplit ? 2
                           : encoding.form == EmulatorForm::kPerSensor
                               ? 1
                               : NumOutputs(spec)),
      columns_per_scene_(IsPerSensorForm(encoding.form)
                             ? static_cast<int>(sensors_.size())
                             : 1) {}

absl::StatusOr<FeatureEncoder> FeatureEncoder::Create(
    const EmulatorSpec& spec, const EmulatorEncoding& e) {
  RETURN_IF_ERROR(ValidateEmulatorSpec(spec));
  RETURN_IF_ERROR(ValidateEncoding(spec, e));
  RangeList r;
  std::vector<Sensor> sensors;
  if (spec.kind == EmulatorKind::kDynamics) {
    const LinearScaling seed = InputScaling(spec);
    for (int i = 0; i < seed.dims(); ++i) r.Add(seed.lo()[i], seed.hi()[i]);
    if (e.straight_flag) r.AddUnit();
  } else {
    auto heading = [&r, &e](const Range& linear) {
      if (e.heading_cos_sin) {
        r.AddUnit();
        r.AddUnit();
      } else {
        r.Add(linear.lo, linear.hi);
      }
    };
    // Where the features' positions can be: the vehicle's pose region, or
    // for the per-sensor form that region enlarged by the sensor offsets.
    Range px = spec.x, py = spec.y;
    if (IsPerSensorForm(e.form)) {
      sensors = SensorLayout(spec.vehicle);
      double reach = 0;
      for (const Sensor& s : sensors) {
        reach = std::max(reach, std::hypot(s.position.x, s.position.y));
      }
      px = {spec.x.lo - reach, spec.x.hi + reach};
      py = {spec.y.lo - reach, spec.y.hi + reach};
      r.Add(px.lo, px.hi);
      r.Add(py.lo, py.hi);
      // A beam's direction: its angle covers the whole circle.
      heading(Range{-kPi, kPi});
    } else {
      r.Add(px.lo, px.hi);
      r.Add(py.lo, py.hi);
      heading(spec.theta);
    }
    // Relative positions are rotations of (obstacle - reference), so each
    // coordinate is bounded by the largest distance between the regions.
    const double reach =
        std::hypot(MaxGap(spec.obstacle_x, px), MaxGap(spec.obstacle_y, py));
    for (int k = 0; k < spec.num_obstacles; ++k) {
      if (e.relative_obstacles) {
        r.Add(-reach, reach);
        r.Add(-reach, reach);
        r.AddUnit();
        r.AddUnit();
      } else {
        r.Add(spec.obstacle_x.lo, spec.obstacle_x.hi);
        r.Add(spec.obstacle_y.lo, spec.obstacle_y.hi);
        heading(spec.obstacle_theta);
      }
    }
    if (e.wall_flags) {
      for (size_t i = 0; i < spec.environment.walls.size(); ++i) r.AddUnit();
    }
    if (e.obstacle_flags) {
      for (int i = 0; i < kFlagsPerObstacle * spec.num_obstacles; ++i) {
        r.AddUnit();
      }
    }
  }
  const Eigen::Index n = static_cast<Eigen::Index>(r.lo.size());
  ASSIGN_OR_RETURN(LinearScaling scaling,
                   LinearScaling::Create(Eigen::Map<VectorXd>(r.lo.data(), n),
                                         Eigen::Map<VectorXd>(r.hi.data(), n)));
  return FeatureEncoder(spec, e, std::move(sensors), std::move(scaling));
}

void FeatureEncoder::RawColumn(const double* in, int column, double* raw,
                               MatrixXd* jacobian) const {
  ColumnWriter w(raw, jacobian);
  const EmulatorEncoding& e = encoding_;
  if (spec_.kind == EmulatorKind::kDynamics) {
    w.Add(in[0], {{0, 1.0}});
    w.Add(in[1], {{1, 1.0}});
    w.Add(in[2], {{2, 1.0}});
    if (e.straight_flag) {
      w.Add(in[2] < kStraightAngleThreshold ? 1.0 : -1.0, {});
    }
    return;
  }
  const double x = in[0], y = in[1], theta = in[2];
  const double c = std::cos(theta), s = std::sin(theta);
  // The reference point and frame the obstacles are seen from: the vehicle
  // (whole-vehicle form) or the sensor and its beam (per-sensor form).
  Vec2 ref{x, y};
  Vec2 dir{c, s};
  double offset = 0.0;  // reference heading = theta + offset
  Vec2 arm{0.0, 0.0};   // ref - (x, y), world frame
  if (IsPerSensorForm(e.form)) {
    const Sensor& sensor = sensors_[column];
    const Pose pose{x, y, theta};
    arm = BodyDirectionToWorld(pose, sensor.position);
    ref = Vec2{x, y} + arm;
    dir = BodyDirectionToWorld(pose, sensor.direction);
    offset = std::atan2(sensor.direction.y, sensor.direction.x);
    // d ref / d theta = (-arm.y, arm.x).
    w.Add(ref.x, {{0, 1.0}, {2, -arm.y}});
    w.Add(ref.y, {{1, 1.0}, {2, arm.x}});
  } else {
    w.Add(x, {{0, 1.0}});
    w.Add(y, {{1, 1.0}});
  }
  w.AddHeading(theta, offset, 2, e.heading_cos_sin);
  for (int k = 0; k < spec_.num_obstacles; ++k) {
    const int i = 3 + 3 * k;
    const double ox = in[i], oy = in[i + 1], otheta = in[i + 2];
    if (!e.relative_obstacles) {
      w.Add(ox, {{i, 1.0}});
      w.Add(oy, {{i + 1, 1.0}});
      w.AddHeading(otheta, 0.0, i + 2, e.heading_cos_sin);
      continue;
    }
    // Obstacle in the reference frame: along = dir . d, across = dir x d,
    // d = obstacle - ref. Both ref and dir turn with theta:
    // d dir / d theta = perp(dir), d ref / d theta = perp(arm).
    const Vec2 d{ox - ref.x, oy - ref.y};
    const double along = Dot(dir, d), across = Cross(dir, d);
    const double dalong_dtheta = across + Cross(dir, arm);
    const double dacross_dtheta = -along - Dot(dir, arm);
    w.Add(along, {{i, dir.x},
                  {i + 1, dir.y},
                  {0, -dir.x},
                  {1, -dir.y},
                  {2, dalong_dtheta}});
    w.Add(across, {{i, -dir.y},
                   {i + 1, dir.x},
                   {0, dir.y},
                   {1, -dir.x},
                   {2, dacross_dtheta}});
    const double rel = otheta - theta - offset;
    w.Add(std::cos(rel), {{i + 2, -std::sin(rel)}, {2, std::sin(rel)}});
    w.Add(std::sin(rel), {{i + 2, std::cos(rel)}, {2, -std::cos(rel)}});
  }
  // Flags are piecewise constant: derivative 0. In the per-sensor form, ref
  // and dir are the sensor's position and beam.
  auto flag = [&w](bool set) { w.Add(set ? 1.0 : -1.0, {}); };
  if (e.wall_flags) {
    for (const Wall& wall : spec_.environment.walls) {
      flag(Dot(wall.normal, dir) < -SensorModel::kEps);
    }
  }
  if (e.obstacle_flags) {
    const VehicleGeometry& g = spec_.vehicle;
    for (int k = 0; k < spec_.num_obstacles; ++k) {
      const Pose obstacle{in[3 + 3 * k], in[4 + 3 * k], in[5 + 3 * k]};
      Vec2 corners[4];
      VehicleCorners(g, obstacle, corners);
      for (const Vec2& corner : corners) flag(Cross(dir, corner - ref) > 0.0);
      const Vec2 q = WorldToBody(obstacle, ref);
      flag(q.x > -g.dist_axle_rear);
      flag(q.x < g.dist_axle_front);
      flag(q.y > -0.5 * g.width);
      flag(q.y < 0.5 * g.width);
    }
  }
}

void FeatureEncoder::Encode(const Eigen::Ref<const MatrixXd>& physical,
                            MatrixXd* features) const {
  const Eigen::Index scenes = physical.cols();
  MatrixXd raw(num_features(), scenes * columns_per_scene_);
  VectorXd scene(num_inputs_);
  for (Eigen::Index p = 0; p < scenes; ++p) {
    scene = physical.col(p);
    if (spec_.kind == EmulatorKind::kSensors) {
      for (int row = 2; row < num_inputs_; row += 3) {
        scene[row] = Wrap(scene[row]);
      }
    }
    for (int col = 0; col < columns_per_scene_; ++col) {
      RawColumn(scene.data(), col, raw.col(p * columns_per_scene_ + col).data(),
                nullptr);
    }
  }
  *features = scaling_.ToScaled(raw);
}

void FeatureEncoder::EncodeJacobian(const Eigen::Ref<const VectorXd>& physical,
                                    std::vector<MatrixXd>* jacobians) const {
  VectorXd scene = physical;
  if (spec_.kind == EmulatorKind::kSensors) {
    for (int row = 2; row < num_inputs_; row += 3) {
      scene[row] = Wrap(scene[row]);
    }
  }
  const VectorXd per_physical = scaling_.PhysicalPerScaled().cwiseInverse();
  VectorXd raw(num_features());
  jacobians->resize(columns_per_scene_);
  for (int col = 0; col < columns_per_scene_; ++col) {
    MatrixXd& j = (*jacobians)[col];
    j.resize(num_features(), num_inputs_);
    RawColumn(scene.data(), col, raw.data(), &j);
    j = per_physical.asDiagonal() * j;
  }
}

}  // namespace roboemu

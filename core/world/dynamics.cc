#include "core/world/dynamics.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "absl/strings/str_format.h"

namespace roboemu {
namespace {

absl::Status Invalid(const char* field, const char* rule, double value) {
  return absl::InvalidArgumentError(
      absl::StrFormat("dynamics.%s: %s, got %.17g", field, rule, value));
}

// The right-turn movement (forward, right, phi) for a control angle above the
// straight threshold (docs/model.md §5).
struct RightTurn {
  double forward, right, phi;
};

RightTurn ComputeRightTurn(const DynamicsOptions& o, double angle) {
  const double w = o.vehicle_width;
  double x_cor, y_cor;
  if (o.steering == SteeringModel::kSeed) {
    // docs/model.md §5, seed eqs. 2.4, 2.5: crossing of both front wheels'
    // perpendiculars.
    const double ta = std::tan(angle);
    const double tb = std::tan(o.steer_scale * angle);
    x_cor = 0.5 * w * (tb + ta) / (tb - ta);
    y_cor = -ta * w * tb / (tb - ta);
  } else {
    // Ackermann: on the rear-axle line, the outside wheel steered by A.
    y_cor = -o.wheelbase;
    x_cor = o.wheelbase / std::tan(angle) - 0.5 * w;
  }
  const double r = std::hypot(x_cor, y_cor);
  const double phi = o.dist_per_interval / r;
  // Seed eq. 2.7 in its sine form, stable for small phi.
  const double chord = 2.0 * r * std::sin(0.5 * phi);
  const double alpha = std::atan2(-y_cor, x_cor);
  return {chord * std::cos(0.5 * phi + alpha),
          chord * std::sin(0.5 * phi + alpha), phi};
}

// Returns the maximum of f over [lo, hi]: a dense scan, then golden-section
// refinement of every sampled local maximum (f is smooth on the interval).
double MaximizeOnInterval(const std::function<double(double)>& f, double lo,
                          double hi) {
  constexpr int kSamples = 4096;
  std::vector<double> xs(kSamples + 1), fs(kSamples + 1);
  for (int i = 0; i <= kSamples; ++i) {
    xs[i] = i == kSamples ? hi : lo + (hi - lo) * i / kSamples;
    fs[i] = f(xs[i]);
  }
  double best = std::max(fs[0], fs[kSamples]);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 1; i < kSamples; ++i) {
    best = std::max(best, fs[i]);
    if (!(fs[i] >= fs[i - 1] && fs[i] >= fs[i + 1])) continue;
    double a = xs[i - 1], b = xs[i + 1];
    double c = b - g * (b - a), d = a + g * (b - a);
    double fc = f(c), fd = f(d);
    for (int it = 0; it < 200 && b - a > 1e-15 * (1.0 + std::abs(a)); ++it) {
      if (fc > fd) {
        b = d;
        d = c;
        fd = fc;
        c = b - g * (b - a);
        fc = f(c);
      } else {
        a = c;
        c = d;
        fc = fd;
        d = a + g * (b - a);
        fd = f(d);
      }
    }
    best = std::max({best, fc, fd});
  }
  return best;
}

}  // namespace

absl::Status ValidateDynamicsOptions(const DynamicsOptions& o) {
  if (!(std::isfinite(o.dist_per_interval) && o.dist_per_interval >= 0.0)) {
    return Invalid("dist_per_interval", "must be >= 0", o.dist_per_interval);
  }
  if (!(std::isfinite(o.vehicle_width) && o.vehicle_width > 0.0)) {
    return Invalid("vehicle_width", "must be > 0", o.vehicle_width);
  }
  if (!(std::isfinite(o.max_steer) && o.max_steer >= kStraightAngleThreshold)) {
    return Invalid("max_steer", "must be >= 1e-9", o.max_steer);
  }
  if (o.steering == SteeringModel::kSeed) {
    if (!(std::isfinite(o.steer_scale) && o.steer_scale > 1.0)) {
      return Invalid("steer_scale", "must be > 1", o.steer_scale);
    }
    if (!(o.steer_scale * o.max_steer < 0.5 * kPi)) {
      return Invalid("max_steer", "steer_scale * max_steer must be < pi/2",
                     o.max_steer);
    }
  } else if (o.steering == SteeringModel::kAckermann) {
    if (!(std::isfinite(o.wheelbase) && o.wheelbase > 0.0)) {
      return Invalid("wheelbase", "must be > 0", o.wheelbase);
    }
    if (!(o.max_steer < std::atan(o.wheelbase / o.vehicle_width))) {
      return Invalid("max_steer", "must be < atan(wheelbase / vehicle_width)",
                     o.max_steer);
    }
  } else {
    return absl::InvalidArgumentError(absl::StrFormat(
        "dynamics.steering: unknown model %d", static_cast<int>(o.steering)));
  }
  return absl::OkStatus();
}

absl::Status ValidateControl(const DynamicsOptions& o, const Control& c) {
  if (c.go != 0 && c.go != 1) {
    return absl::InvalidArgumentError(
        absl::StrFormat("control.go: must be 0 or 1, got %d", c.go));
  }
  if (c.turn != -1 && c.turn != 1) {
    return absl::InvalidArgumentError(
        absl::StrFormat("control.turn: must be -1 or +1, got %d", c.turn));
  }
  if (!(std::isfinite(c.angle) && c.angle >= 0.0 && c.angle <= o.max_steer)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("control.angle: must be in [0, %.17g], got %.17g",
                        o.max_steer, c.angle));
  }
  return absl::OkStatus();
}

Movement ComputeMovement(const DynamicsOptions& o, const Control& c) {
  if (c.go == 0) return {0.0, 0.0, 0.0};
  if (c.angle < kStraightAngleThreshold) return {o.dist_per_interval, 0.0, 0.0};
  const RightTurn t = ComputeRightTurn(o, c.angle);
  if (c.turn < 0) return {t.forward, -t.right, -t.phi};
  return {t.forward, t.right, t.phi};
}

Pose StepPose(const Pose& pose, const Movement& m) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return {pose.x + m.forward * c - m.left * s,
          pose.y + m.forward * s + m.left * c,
          WrapAngle(pose.theta + m.dtheta)};
}

std::vector<Pose> Rollout(const DynamicsOptions& o, const Pose& start,
                          absl::Span<const Control> controls) {
  std::vector<Pose> poses;
  poses.reserve(controls.size() + 1);
  poses.push_back(start);
  for (const Control& c : controls) {
    poses.push_back(StepPose(poses.back(), ComputeMovement(o, c)));
  }
  return poses;
}

MovementBounds ComputeMovementBounds(const DynamicsOptions& o) {
  // go = 0 gives (0, 0, 0), angle = 0 gives (s, 0, 0); turning angles span
  // [1e-9, max_steer] and left/right turns mirror each other.
  const double lo = kStraightAngleThreshold, hi = o.max_steer;
  const double s = o.dist_per_interval;
  const double max_forward = MaximizeOnInterval(
      [&](double a) { return ComputeRightTurn(o, a).forward; }, lo, hi);
  const double min_forward = -MaximizeOnInterval(
      [&](double a) { return -ComputeRightTurn(o, a).forward; }, lo, hi);
  const double max_right = MaximizeOnInterval(
      [&](double a) { return ComputeRightTurn(o, a).right; }, lo, hi);
  const double max_phi = MaximizeOnInterval(
      [&](double a) { return ComputeRightTurn(o, a).phi; }, lo, hi);
  const double min_right = -MaximizeOnInterval(
      [&](double a) { return -ComputeRightTurn(o, a).right; }, lo, hi);
  const double side = std::max({0.0, max_right, -min_right});
  MovementBounds b;
  b.lo.forward = std::min({0.0, s, min_forward});
  b.hi.forward = std::max({0.0, s, max_forward});
  b.lo.left = -side;
  b.hi.left = side;
  b.lo.dtheta = -std::max(0.0, max_phi);
  b.hi.dtheta = std::max(0.0, max_phi);
  return b;
}

}  // namespace roboemu

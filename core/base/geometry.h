// Plane geometry shared by the vehicle models. Units throughout roboemu: metres
// and radians. World frame: x to the right, y up (docs/model.md §1).
#ifndef ROBOEMU_CORE_BASE_GEOMETRY_H_
#define ROBOEMU_CORE_BASE_GEOMETRY_H_

#include <cmath>

namespace roboemu {

inline constexpr double kPi = 3.14159265358979323846;

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
// z component of the 3-D cross product.
inline double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

// A vehicle pose: (x, y) is the centre of the front axle, theta the heading
// from +x, counter-clockwise positive.
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

// Returns `angle` wrapped to [-pi, pi).
inline double WrapAngle(double angle) {
  double wrapped = std::fmod(angle + kPi, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  wrapped -= kPi;
  return wrapped >= kPi ? -kPi : wrapped;
}

// Body frame: u forward along the heading, v to the left (docs/model.md §1).
inline Vec2 BodyDirectionToWorld(const Pose& pose, Vec2 dir) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return {dir.x * c - dir.y * s, dir.x * s + dir.y * c};
}
inline Vec2 BodyToWorld(const Pose& pose, Vec2 body) {
  return Vec2{pose.x, pose.y} + BodyDirectionToWorld(pose, body);
}
inline Vec2 WorldToBody(const Pose& pose, Vec2 world) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const Vec2 d = world - Vec2{pose.x, pose.y};
  return {d.x * c + d.y * s, -d.x * s + d.y * c};
}

}  // namespace roboemu

#endif  // ROBOEMU_CORE_BASE_GEOMETRY_H_

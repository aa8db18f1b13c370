#include "server/scene_svg.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_replace.h"
#include "core/base/status_macros.h"
#include "core/world/sensors.h"
#include "core/world/vehicle.h"

namespace roboemu::server {
namespace {

// An axis-aligned box in world coordinates.
struct Box {
  double lo_x = std::numeric_limits<double>::infinity();
  double lo_y = std::numeric_limits<double>::infinity();
  double hi_x = -std::numeric_limits<double>::infinity();
  double hi_y = -std::numeric_limits<double>::infinity();

  void Include(Vec2 p) {
    lo_x = std::min(lo_x, p.x);
    lo_y = std::min(lo_y, p.y);
    hi_x = std::max(hi_x, p.x);
    hi_y = std::max(hi_y, p.y);
  }
};

// SVG user space is y-down: world (x, y) is drawn at (x, -y).
std::string Point(Vec2 p) { return absl::StrFormat("%.4f,%.4f", p.x, -p.y); }

// Returns `text` safe inside an XML element.
std::string XmlEscape(absl::string_view text) {
  return absl::StrReplaceAll(text,
                             {{"&", "&amp;"}, {"<", "&lt;"}, {">", "&gt;"}});
}

std::string LineElement(Vec2 a, Vec2 b, absl::string_view attributes,
                        absl::string_view title) {
  return absl::StrFormat(
      "<line x1=\"%.4f\" y1=\"%.4f\" x2=\"%.4f\" y2=\"%.4f\" %s>"
      "<title>%s</title></line>\n",
      a.x, -a.y, b.x, -b.y, attributes, XmlEscape(title));
}

// The part of the wall's face {q : normal.q = offset} inside `box`, by
// clipping the face line's parameter to each slab; false if it misses.
bool FaceInBox(const Wall& wall, const Box& box, Vec2* a, Vec2* b) {
  const Vec2 origin = wall.offset * wall.normal;
  const Vec2 along{-wall.normal.y, wall.normal.x};
  double t0 = -std::numeric_limits<double>::infinity();
  double t1 = std::numeric_limits<double>::infinity();
  const double starts[2] = {origin.x, origin.y};
  const double steps[2] = {along.x, along.y};
  const double los[2] = {box.lo_x, box.lo_y};
  const double his[2] = {box.hi_x, box.hi_y};
  for (int axis = 0; axis < 2; ++axis) {
    if (steps[axis] == 0) {
      if (starts[axis] < los[axis] || starts[axis] > his[axis]) return false;
      continue;
    }
    double enter = (los[axis] - starts[axis]) / steps[axis];
    double leave = (his[axis] - starts[axis]) / steps[axis];
    if (enter > leave) std::swap(enter, leave);
    t0 = std::max(t0, enter);
    t1 = std::min(t1, leave);
  }
  if (t0 >= t1) return false;
  *a = origin + t0 * along;
  *b = origin + t1 * along;
  return true;
}

std::string VehicleElement(const VehicleGeometry& geometry, const Pose& pose,
                           absl::string_view fill, absl::string_view title) {
  Vec2 corners[4];
  VehicleCorners(geometry, pose, corners);
  return absl::StrFormat(
      "<polygon class=\"vehicle\" points=\"%s %s %s %s\" fill=\"%s\" "
      "stroke=\"#222\" stroke-width=\"0.03\"><title>%s</title></polygon>\n",
      Point(corners[0]), Point(corners[1]), Point(corners[2]),
      Point(corners[3]), fill, XmlEscape(title));
}

}  // namespace

absl::StatusOr<std::string> RenderSceneSvg(const EmulatorSpec& spec,
                                           const Pose& pose,
                                           const std::vector<Pose>& obstacles,
                                           absl::Span<const double> network) {
  if (spec.kind != EmulatorKind::kSensors) {
    return absl::FailedPreconditionError(
        "model: a scene needs a sensors emulator, this one emulates dynamics");
  }
  if (static_cast<int>(obstacles.size()) != spec.num_obstacles) {
    return absl::InvalidArgumentError(
        absl::StrCat("obstacles: the emulator takes ", spec.num_obstacles,
                     " obstructing vehicles, got ", obstacles.size()));
  }
  ASSIGN_OR_RETURN(SensorModel sensors,
                   SensorModel::Create(spec.vehicle, spec.environment));
  if (static_cast<int>(network.size()) != sensors.num_sensors()) {
    return absl::InvalidArgumentError(
        absl::StrCat("network: ", sensors.num_sensors(),
                     " readings expected, got ", network.size()));
  }
  std::vector<double> exact(sensors.num_sensors());
  sensors.ComputeReadings(pose, obstacles, absl::MakeSpan(exact));

  const VehicleGeometry& geometry = spec.vehicle;
  const double range = geometry.sensor_range;
  Box box;
  std::vector<Pose> vehicles = obstacles;
  vehicles.push_back(pose);
  for (const Pose& vehicle : vehicles) {
    Vec2 corners[4];
    VehicleCorners(geometry, vehicle, corners);
    for (Vec2 corner : corners) box.Include(corner);
  }
  std::vector<Vec2> starts, directions;
  for (const Sensor& sensor : sensors.sensors()) {
    starts.push_back(BodyToWorld(pose, sensor.position));
    directions.push_back(BodyDirectionToWorld(pose, sensor.direction));
    box.Include(starts.back() + range * directions.back());
    box.Include(starts.back() - range * directions.back());
  }
  const double margin = 0.5;
  box.lo_x -= margin;
  box.lo_y -= margin;
  box.hi_x += margin;
  box.hi_y += margin;
  const double width = box.hi_x - box.lo_x, height = box.hi_y - box.lo_y;

  std::string svg = absl::StrFormat(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"%.4f %.4f %.4f "
      "%.4f\" width=\"%d\" height=\"%d\">\n",
      box.lo_x, -box.hi_y, width, height, 720,
      static_cast<int>(std::lround(720 * height / width)));
  absl::StrAppend(&svg, "<g id=\"walls\">\n");
  for (size_t i = 0; i < spec.environment.walls.size(); ++i) {
    const Wall& wall = spec.environment.walls[i];
    Vec2 a, b;
    if (!FaceInBox(wall, box, &a, &b)) continue;
    // A broad band on the wall's side of its face.
    const double band = 0.4;
    const Vec2 inward = -0.5 * band * wall.normal;
    absl::StrAppend(
        &svg, LineElement(
                  a + inward, b + inward,
                  absl::StrFormat("class=\"wall\" stroke=\"#9e9e9e\" "
                                  "stroke-width=\"%.2f\"",
                                  band),
                  absl::StrFormat("wall %d: (%g, %g).q < %g", i, wall.normal.x,
                                  wall.normal.y, wall.offset)));
  }
  absl::StrAppend(&svg, "</g>\n<g id=\"vehicles\">\n");
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const Pose& o = obstacles[i];
    absl::StrAppend(
        &svg, VehicleElement(geometry, o, "#f2c26b",
                             absl::StrFormat("obstacle %d at (%g, %g, %g)",
                                             i + 1, o.x, o.y, o.theta)));
  }
  absl::StrAppend(&svg,
                  VehicleElement(geometry, pose, "#7fb3e6",
                                 absl::StrFormat("main vehicle at (%g, %g, %g)",
                                                 pose.x, pose.y, pose.theta)));
  absl::StrAppend(&svg, "</g>\n<g id=\"beams\">\n");
  for (int i = 0; i < sensors.num_sensors(); ++i) {
    const Vec2 p = starts[i], u = directions[i];
    absl::StrAppend(
        &svg,
        LineElement(p, p + exact[i] * u,
                    "class=\"beam exact\" stroke=\"#2b7bba\" "
                    "stroke-width=\"0.06\" stroke-opacity=\"0.6\"",
                    absl::StrFormat("sensor %d exact: %.6g", i, exact[i])),
        LineElement(p, p + network[i] * u,
                    "class=\"beam network\" stroke=\"#d62728\" "
                    "stroke-width=\"0.025\" stroke-dasharray=\"0.08 0.05\"",
                    absl::StrFormat("sensor %d network: %.6g (error %.3g)", i,
                                    network[i], network[i] - exact[i])));
  }
  absl::StrAppend(&svg, "</g>\n</svg>\n");
  return svg;
}

}  // namespace roboemu::server

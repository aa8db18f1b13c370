#include "client/rollout_svg.h"

#include <algorithm>
#include <limits>

#include "absl/strings/str_format.h"
#include "client/render_command.h"
#include "client/svg.h"
#include "core/controller/evaluation.h"
#include "core/world/vehicle.h"

namespace roboemu::client {
namespace {

constexpr const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c",
                                    "#9467bd", "#8c564b", "#e377c2",
                                    "#17becf", "#bcbd22", "#7f7f7f"};

std::vector<Vec2> Body(const VehicleGeometry& g, const Pose& pose) {
  Vec2 corners[4];
  VehicleCorners(g, pose, corners);
  return {corners[0], corners[1], corners[2], corners[3]};
}

// A writer whose view holds every pose with a margin and the wall's face,
// the walls drawn.
SvgWriter Canvas(const Task& task, const std::vector<Trajectory>& runs) {
  double lo_x = std::numeric_limits<double>::infinity(), lo_y = 0;
  double hi_x = -lo_x, hi_y = 0;
  for (const Trajectory& t : runs) {
    for (const Scene& scene : t.poses) {
      for (const Pose& p : scene) {
        lo_x = std::min(lo_x, p.x);
        hi_x = std::max(hi_x, p.x);
        lo_y = std::min(lo_y, p.y);
        hi_y = std::max(hi_y, p.y);
      }
    }
  }
  const double margin = 1.5 + task.vehicle.dist_axle_rear;
  lo_x -= margin, lo_y -= margin, hi_x += margin, hi_y += margin;
  SvgWriter svg(lo_x, lo_y, hi_x, hi_y, 1000);
  DrawWalls(&svg, task.environment, lo_x, lo_y, hi_x, hi_y);
  return svg;
}

std::vector<Vec2> Path(const Trajectory& t, size_t vehicle) {
  std::vector<Vec2> points;
  for (const Scene& scene : t.poses) {
    points.push_back({scene[vehicle].x, scene[vehicle].y});
  }
  return points;
}

}  // namespace

std::string RolloutSvg(const Task& task,
                       const std::vector<Trajectory>& trajectories,
                       int body_every) {
  SvgWriter svg = Canvas(task, trajectories);
  for (size_t s = 0; s < trajectories.size(); ++s) {
    const Trajectory& t = trajectories[s];
    const TaskOutcome outcome = ScoreTrajectory(task, t);
    svg.BeginGroup(absl::StrFormat("scene-%d", s), "scene");
    SvgStyle path;
    path.stroke = kColours[s % std::size(kColours)];
    path.stroke_width = 0.05;
    path.css_class = "path";
    SvgStyle body = path;
    body.stroke_width = 0.02;
    body.opacity = 0.5;
    body.css_class = "body";
    for (size_t v = 0; v < task.vehicles.size(); ++v) {
      svg.Polyline(Path(t, v), path,
                   absl::StrFormat("scene %d vehicle %d: %s, error %.3g", s, v,
                                   outcome.success ? "success" : "failure",
                                   outcome.error));
      for (size_t k = 0; k < t.poses.size(); k += std::max(body_every, 1)) {
        svg.Polygon(Body(task.vehicle, t.poses[k][v]), body);
      }
    }
    const int hit = FirstCollisionStep(task, t);
    if (hit >= 0) {
      SvgStyle ring;
      ring.stroke = "#d62728";
      ring.stroke_width = 0.08;
      ring.css_class = "collision";
      for (const Pose& p : t.poses[hit]) {
        svg.Circle({p.x, p.y}, 0.6, ring,
                   absl::StrFormat("scene %d collides after step %d", s, hit));
      }
    }
    svg.EndGroup();
  }
  return svg.ToString();
}

std::string AnimatedRolloutSvg(const Task& task, const Trajectory& trajectory,
                               double seconds_per_step) {
  SvgWriter svg = Canvas(task, {trajectory});
  for (size_t v = 0; v < task.vehicles.size(); ++v) {
    SvgStyle path;
    path.stroke = kColours[v % std::size(kColours)];
    path.opacity = 0.4;
    path.css_class = "path";
    svg.Polyline(Path(trajectory, v), path);
    std::vector<std::vector<Vec2>> frames;
    for (const Scene& scene : trajectory.poses) {
      frames.push_back(Body(task.vehicle, scene[v]));
    }
    SvgStyle body;
    body.stroke = path.stroke;
    body.fill = path.stroke;
    body.opacity = 0.7;
    body.css_class = "body";
    svg.AnimatedPolygon(frames, seconds_per_step, body);
  }
  return svg.ToString();
}

}  // namespace roboemu::client

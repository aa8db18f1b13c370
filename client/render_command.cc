#include "client/render_command.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/simulate_command.h"
#include "client/svg.h"
#include "core/world/environment.h"
#include "core/world/sensors.h"
#include "core/base/status_macros.h"
#include "core/world/vehicle.h"

namespace roboemu::client {
namespace {

const char* FaceName(Face face) {
  switch (face) {
    case Face::kRight: return "right";
    case Face::kLeft: return "left";
    case Face::kFront: return "front";
    case Face::kRear: return "rear";
  }
  return "?";
}

// Keeps the part of `polygon` with a.q < b (Sutherland-Hodgman, one edge).
std::vector<Vec2> ClipToHalfPlane(const std::vector<Vec2>& polygon,
                                  const Wall& w) {
  std::vector<Vec2> out;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    const double da = Dot(w.normal, a) - w.offset;
    const double db = Dot(w.normal, b) - w.offset;
    if (da <= 0) out.push_back(a);
    if ((da < 0) != (db < 0) && da != db) {
      out.push_back(a + (da / (da - db)) * (b - a));
    }
  }
  return out;
}

std::string Rgb(double r, double g, double b) {
  auto c = [](double v) {
    return static_cast<int>(std::lround(255 * std::clamp(v, 0.0, 1.0)));
  };
  return absl::StrFormat("#%02x%02x%02x", c(r), c(g), c(b));
}

// Positive readings from orange (near) to green (far); negative ones from
// red (shallow) to purple (deep).
std::string BeamColour(double reading, double range) {
  const double t = std::min(1.0, std::abs(reading) / range);
  if (reading >= 0) return Rgb(1.0 - 0.8 * t, 0.5 + 0.2 * t, 0.1 + 0.1 * t);
  return Rgb(0.85 - 0.35 * t, 0.1, 0.1 + 0.6 * t);
}

}  // namespace

void DrawVehicle(SvgWriter* svg, const VehicleGeometry& g, const Pose& pose,
                 const std::string& fill, absl::string_view title) {
  Vec2 c[4];
  VehicleCorners(g, pose, c);
  SvgStyle body;
  body.fill = fill;
  body.stroke = "#222222";
  body.stroke_width = 0.03;
  body.css_class = "vehicle";
  svg->Polygon({c[0], c[1], c[2], c[3]}, body, title);
  // The front axle centre and the heading.
  SvgStyle axle;
  axle.stroke = "#222222";
  axle.stroke_width = 0.03;
  svg->Line(BodyToWorld(pose, {0, -0.5 * g.width}),
            BodyToWorld(pose, {0, 0.5 * g.width}), axle);
  SvgStyle dot;
  dot.stroke = "none";
  dot.fill = "#222222";
  svg->Circle({pose.x, pose.y}, 0.05, dot);
}

void DrawWalls(SvgWriter* svg, const Environment& env, double lo_x,
               double lo_y, double hi_x, double hi_y) {
  svg->BeginGroup("walls");
  SvgStyle wall_style;
  wall_style.fill = "#9e9e9e";
  wall_style.stroke = "#555555";
  wall_style.css_class = "wall";
  for (size_t i = 0; i < env.walls.size(); ++i) {
    const std::vector<Vec2> poly = ClipToHalfPlane(
        {{lo_x, lo_y}, {hi_x, lo_y}, {hi_x, hi_y}, {lo_x, hi_y}},
        env.walls[i]);
    if (poly.size() >= 3) {
      svg->Polygon(poly, wall_style,
                   absl::StrFormat("wall %d: (%g, %g).q < %g", i,
                                   env.walls[i].normal.x,
                                   env.walls[i].normal.y, env.walls[i].offset));
    }
  }
  svg->EndGroup();
}


absl::StatusOr<Pose> ParsePose(absl::string_view text,
                               absl::string_view flag) {
  std::vector<absl::string_view> parts = absl::StrSplit(text, ',');
  double v[3];
  if (parts.size() != 3) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: must be x,y,theta (three numbers), got \"%s\"", flag, text));
  }
  for (int i = 0; i < 3; ++i) {
    if (!absl::SimpleAtod(absl::StripAsciiWhitespace(parts[i]), &v[i]) ||
        !std::isfinite(v[i])) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s: component %d must be a finite number, got \"%s\"", flag, i + 1,
          parts[i]));
    }
  }
  return Pose{v[0], v[1], v[2]};
}

absl::StatusOr<std::string> RenderScene(const RenderOptions& options) {
  const VehicleGeometry& g = options.model.vehicle;
  ASSIGN_OR_RETURN(Environment env,
                   NamedEnvironment(options.env, options.model.wall_thickness));
  ASSIGN_OR_RETURN(SensorModel model, SensorModel::Create(g, env));
  std::vector<double> readings(model.num_sensors());
  model.ComputeReadings(options.pose, options.obstacles,
                        absl::MakeSpan(readings));

  // The view: every vehicle and every beam at full range, plus a margin.
  double lo_x = options.pose.x, hi_x = lo_x, lo_y = options.pose.y,
         hi_y = lo_y;
  auto include = [&](Vec2 p) {
    lo_x = std::min(lo_x, p.x);
    hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y);
    hi_y = std::max(hi_y, p.y);
  };
  std::vector<Pose> all = options.obstacles;
  all.push_back(options.pose);
  for (const Pose& p : all) {
    Vec2 c[4];
    VehicleCorners(g, p, c);
    for (const Vec2& q : c) include(q);
  }
  for (const Sensor& s : model.sensors()) {
    const Vec2 p = BodyToWorld(options.pose, s.position);
    const Vec2 u = BodyDirectionToWorld(options.pose, s.direction);
    include(p + g.sensor_range * u);
  }
  const double margin = 0.5 + 0.05 * std::max(hi_x - lo_x, hi_y - lo_y);
  lo_x -= margin;
  hi_x += margin;
  lo_y -= margin;
  hi_y += margin + 1.2;  // room for the legend
  SvgWriter svg(lo_x, lo_y, hi_x, hi_y, options.width_px);

  DrawWalls(&svg, env, lo_x, lo_y, hi_x, hi_y);

  svg.BeginGroup("vehicles");
  for (size_t i = 0; i < options.obstacles.size(); ++i) {
    const Pose& p = options.obstacles[i];
    DrawVehicle(&svg, g, p, "#f2c26b",
                absl::StrFormat("obstacle %d at (%g, %g, %g)", i + 1, p.x, p.y,
                                p.theta));
  }
  DrawVehicle(&svg, g, options.pose, "#7fb3e6",
              absl::StrFormat("main vehicle at (%g, %g, %g)", options.pose.x,
                              options.pose.y, options.pose.theta));
  svg.EndGroup();

  svg.BeginGroup("beams");
  const double range = g.sensor_range;
  for (int i = 0; i < model.num_sensors(); ++i) {
    const Sensor& s = model.sensors()[i];
    const Vec2 p = BodyToWorld(options.pose, s.position);
    const Vec2 u = BodyDirectionToWorld(options.pose, s.direction);
    const double r = readings[i];
    SvgStyle style;
    style.css_class = "beam";
    style.stroke = BeamColour(r, range);
    style.stroke_width = r == range ? 0.015 : 0.03;
    if (r == range) style.opacity = 0.5;
    // A negative reading is drawn backwards, dashed: the depth inside.
    if (r < 0) style.dash = "0.08 0.05";
    svg.Line(p, p + r * u, style,
             absl::StrFormat("sensor %d (%s %d): %.17g", i, FaceName(s.face),
                             s.index_on_face, r));
  }
  svg.EndGroup();

  svg.BeginGroup("legend");
  const double ts = 0.25;
  const Vec2 top{lo_x + 0.3, hi_y - 0.35};
  const struct {
    double reading;
    const char* text;
  } rows[] = {{range, "reading = R: nothing within range"},
              {0.3 * range, "0 <= reading < R: distance, orange near, green far"},
              {-0.5 * range, "reading < 0: inside a wall/vehicle, drawn backwards"}};
  for (int k = 0; k < 3; ++k) {
    const Vec2 a{top.x, top.y - 0.35 * k};
    SvgStyle st;
    st.stroke = BeamColour(rows[k].reading, range);
    st.stroke_width = 0.05;
    if (rows[k].reading < 0) st.dash = "0.08 0.05";
    svg.Line(a, a + Vec2{0.6, 0}, st);
    svg.Text(a + Vec2{0.8, -0.08}, rows[k].text, ts);
  }
  svg.EndGroup();
  return svg.ToString();
}

absl::Status RunRender(const RenderOptions& options) {
  ASSIGN_OR_RETURN(std::string svg, RenderScene(options));
  return WriteOutput(options.output, svg);
}

}  // namespace roboemu::client

#include "client/render_command.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "api/world_conversions.h"
#include "client/command_error.h"
#include "client/file_io.h"
#include "client/query_command.h"
#include "client/stubs.h"
#include "client/svg.h"
#include "core/base/status_macros.h"
#include "core/world/environment.h"
#include "core/world/sensors.h"
#include "core/world/vehicle.h"

namespace roboemu::client {
namespace {

const char* FaceName(Face face) {
  switch (face) {
    case Face::kRight:
      return "right";
    case Face::kLeft:
      return "left";
    case Face::kFront:
      return "front";
    case Face::kRear:
      return "rear";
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

// The world rectangle of a scene.
struct SceneBox {
  double lo_x, lo_y, hi_x, hi_y;
};

// Text size of the scenes' legends, world units.
constexpr double kLegendSize = 0.25;

SvgTextStyle LegendText() {
  SvgTextStyle style;
  style.css_class = "legend-entry";
  return style;
}

// Every vehicle and every beam at full range, plus a margin, plus
// `legend_room` above and the width of the legend, whose entries start 1.1
// right of the left edge, with `legend_texts` whole.
SceneBox SceneBounds(const VehicleGeometry& g, const SensorModel& sensors,
                     const Pose& pose, const std::vector<Pose>& obstacles,
                     double legend_room,
                     const std::vector<std::string>& legend_texts) {
  SceneBox b{pose.x, pose.y, pose.x, pose.y};
  auto include = [&b](Vec2 p) {
    b.lo_x = std::min(b.lo_x, p.x);
    b.hi_x = std::max(b.hi_x, p.x);
    b.lo_y = std::min(b.lo_y, p.y);
    b.hi_y = std::max(b.hi_y, p.y);
  };
  std::vector<Pose> all = obstacles;
  all.push_back(pose);
  for (const Pose& p : all) {
    Vec2 c[4];
    VehicleCorners(g, p, c);
    for (const Vec2& q : c) include(q);
  }
  for (const Sensor& s : sensors.sensors()) {
    include(BodyToWorld(pose, s.position) +
            g.sensor_range * BodyDirectionToWorld(pose, s.direction));
  }
  const double margin = 0.5 + 0.05 * std::max(b.hi_x - b.lo_x, b.hi_y - b.lo_y);
  b = {b.lo_x - margin, b.lo_y - margin, b.hi_x + margin,
       b.hi_y + margin + legend_room};
  for (const std::string& text : legend_texts) {
    b.hi_x = std::max(
        b.hi_x, b.lo_x + 1.1 + EstimateTextWidth(text, kLegendSize) + 0.3);
  }
  return b;
}

// The obstacles, then the main vehicle, as one "vehicles" group.
void DrawVehicles(SvgWriter* svg, const VehicleGeometry& g, const Pose& pose,
                  const std::vector<Pose>& obstacles) {
  svg->BeginGroup("vehicles");
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const Pose& p = obstacles[i];
    DrawVehicle(svg, g, p, "#f2c26b",
                absl::StrFormat("obstacle %d at (%g, %g, %g)", i + 1, p.x, p.y,
                                p.theta));
  }
  DrawVehicle(svg, g, pose, "#7fb3e6",
              absl::StrFormat("main vehicle at (%g, %g, %g)", pose.x, pose.y,
                              pose.theta));
  svg->EndGroup();
}

// render --model: the model's beams solid blue, the analytical emulator's
// dashed red with a dot at each reading; the legend says so.
constexpr double kReadingDotRadius = 0.06;
constexpr char kEmulatorLegend[] =
    "analytical emulator: dashed red line, dot at its reading";

SvgStyle ModelBeamStyle(const std::string& css_class) {
  SvgStyle style;
  style.stroke = "#1f77b4";
  style.stroke_width = 0.03;
  style.css_class = css_class;
  return style;
}

SvgStyle EmulatorBeamStyle(const std::string& css_class) {
  SvgStyle style;
  style.stroke = "#d62728";
  style.stroke_width = 0.015;
  style.dash = "0.06 0.05";
  style.css_class = css_class;
  return style;
}

SvgStyle ReadingDotStyle(const std::string& css_class) {
  SvgStyle style;
  style.stroke = "#d62728";
  style.fill = "#d62728";
  style.stroke_width = 0.01;
  style.css_class = css_class;
  return style;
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

void DrawWalls(SvgWriter* svg, const Environment& env, double lo_x, double lo_y,
               double hi_x, double hi_y) {
  svg->BeginGroup("walls");
  SvgStyle wall_style;
  wall_style.fill = "#9e9e9e";
  wall_style.stroke = "#555555";
  wall_style.css_class = "wall";
  for (size_t i = 0; i < env.walls.size(); ++i) {
    const std::vector<Vec2> poly = ClipToHalfPlane(
        {{lo_x, lo_y}, {hi_x, lo_y}, {hi_x, hi_y}, {lo_x, hi_y}}, env.walls[i]);
    if (poly.size() >= 3) {
      svg->Polygon(
          poly, wall_style,
          absl::StrFormat("wall %d: (%g, %g).q < %g", i, env.walls[i].normal.x,
                          env.walls[i].normal.y, env.walls[i].offset));
    }
  }
  svg->EndGroup();
}

absl::StatusOr<Pose> ParsePose(absl::string_view text, absl::string_view flag) {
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
  const double range = g.sensor_range;

  const struct {
    double reading;
    const char* text;
  } rows[] = {
      {range, "reading = R: nothing within range"},
      {0.3 * range, "0 <= reading < R: distance, orange near, green far"},
      {-0.5 * range, "reading < 0: inside a wall/vehicle, drawn backwards"}};
  const SceneBox box =
      SceneBounds(g, model, options.pose, options.obstacles, 1.2,
                  {rows[0].text, rows[1].text, rows[2].text});
  const double lo_x = box.lo_x, lo_y = box.lo_y, hi_x = box.hi_x,
               hi_y = box.hi_y;
  SvgWriter svg(lo_x, lo_y, hi_x, hi_y, options.width_px);

  DrawWalls(&svg, env, lo_x, lo_y, hi_x, hi_y);

  DrawVehicles(&svg, g, options.pose, options.obstacles);

  svg.BeginGroup("beams");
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
  const Vec2 top{lo_x + 0.3, hi_y - 0.35};
  for (int k = 0; k < 3; ++k) {
    const Vec2 a{top.x, top.y - 0.35 * k};
    SvgStyle st;
    st.stroke = BeamColour(rows[k].reading, range);
    st.stroke_width = 0.05;
    if (rows[k].reading < 0) st.dash = "0.08 0.05";
    svg.Line(a, a + Vec2{0.6, 0}, st);
    svg.Text(a + Vec2{0.8, -0.08}, rows[k].text, kLegendSize, LegendText());
  }
  svg.EndGroup();
  return svg.ToString();
}

absl::StatusOr<std::string> RenderModelComparison(
    const ModelComparison& comparison) {
  const VehicleGeometry& g = comparison.vehicle;
  const Pose& pose = comparison.pose;
  ASSIGN_OR_RETURN(SensorModel sensors,
                   SensorModel::Create(g, comparison.environment));
  if (static_cast<int>(comparison.model_readings.size()) !=
      sensors.num_sensors()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "model readings: must be one per sensor (%d), got %d",
        sensors.num_sensors(), comparison.model_readings.size()));
  }
  std::vector<double> truth(sensors.num_sensors());
  sensors.ComputeReadings(pose, comparison.obstacles, absl::MakeSpan(truth));
  const std::string model_text = absl::StrCat(
      "model ", comparison.model_id, ": solid blue line to its reading");
  const SceneBox box = SceneBounds(g, sensors, pose, comparison.obstacles, 0.9,
                                   {model_text, kEmulatorLegend});
  SvgWriter svg(box.lo_x, box.lo_y, box.hi_x, box.hi_y, comparison.width_px);
  DrawWalls(&svg, comparison.environment, box.lo_x, box.lo_y, box.hi_x,
            box.hi_y);
  DrawVehicles(&svg, g, pose, comparison.obstacles);
  svg.BeginGroup("beams");
  for (int i = 0; i < sensors.num_sensors(); ++i) {
    const Sensor& s = sensors.sensors()[i];
    const Vec2 p = BodyToWorld(pose, s.position);
    const Vec2 u = BodyDirectionToWorld(pose, s.direction);
    const double m = comparison.model_readings[i], e = truth[i];
    const std::string title = absl::StrFormat(
        "sensor %d: model %.6g, emulator %.6g, error %.3g", i, m, e, m - e);
    svg.Line(p, p + m * u, ModelBeamStyle("model-beam"), title);
    svg.Line(p, p + e * u, EmulatorBeamStyle("emulator-beam"), title);
    svg.Circle(p + e * u, kReadingDotRadius,
               ReadingDotStyle("emulator-reading"), title);
  }
  svg.EndGroup();
  // The legend's samples are drawn with the beams' own styles.
  svg.BeginGroup("legend");
  const Vec2 top{box.lo_x + 0.3, box.hi_y - 0.35};
  const Vec2 second = top - Vec2{0, 0.35};
  svg.Line(top, top + Vec2{0.6, 0}, ModelBeamStyle("legend-model-beam"));
  svg.Text(top + Vec2{0.8, -0.08}, model_text, kLegendSize, LegendText());
  svg.Line(second, second + Vec2{0.6, 0},
           EmulatorBeamStyle("legend-emulator-beam"));
  svg.Circle(second + Vec2{0.6, 0}, kReadingDotRadius,
             ReadingDotStyle("legend-emulator-reading"));
  svg.Text(second + Vec2{0.8, -0.08}, kEmulatorLegend, kLegendSize,
           LegendText());
  svg.EndGroup();
  return svg.ToString();
}

void AddRenderCommand(CLI::App* app, RenderCommandOptions* options) {
  RenderOptions* render = &options->render;
  options->command =
      app->add_subcommand("render", "draw a scene and its beams as SVG");
  CLI::App* cmd = options->command;
  // --env is required unless --model (a remote render) is given.
  options->env_option = cmd->add_option("--env", render->env, "environment")
                            ->check(CLI::IsMember({"straight", "l_shape"}));
  cmd->add_option("--pose", options->pose_text, "main vehicle x,y,theta")
      ->required();
  cmd->add_option("--obstacle", options->obstacle_texts,
                  "obstructing vehicle x,y,theta (repeatable)");
  cmd->add_option("--output,-o", render->output, "SVG file, - for stdout")
      ->required();
  AddGeometryFlags(cmd, &render->model);
  cmd->add_option("--model", options->model_id,
                  "draw this model's readings beside the emulator's "
                  "(server; the environment is the model's)");
  AddRemoteFlags(cmd, &options->flags);
}

namespace {

using RowMatrixXd =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// `render --model`: the scene in the model's environment with the model's
// readings (queried from the server) beside the analytical emulator's.
int RunModelRender(const RenderCommandOptions& options, const Pose& pose,
                   const std::vector<Pose>& obstacles) {
  std::vector<double> row = {pose.x, pose.y, pose.theta};
  for (const Pose& o : obstacles) row.insert(row.end(), {o.x, o.y, o.theta});
  absl::StatusOr<Stubs> stubs = OpenStubs(options.flags);
  if (!stubs.ok()) return FailServer(options.flags.json, stubs.status());
  absl::StatusOr<v1::Model> model =
      GetModel(options.flags, *stubs, options.model_id);
  if (!model.ok()) return FailServer(options.flags.json, model.status());
  if (model->kind() != v1::EMULATOR_KIND_SENSORS) {
    return FailUsage(options.flags.json,
                     absl::InvalidArgumentError(absl::StrFormat(
                         "render --model: model %s is not a sensors emulator",
                         model->id())));
  }
  if (static_cast<int>(row.size()) != model->num_inputs()) {
    return FailUsage(
        options.flags.json,
        absl::InvalidArgumentError(absl::StrFormat(
            "render --model: model %s takes %d obstructing vehicles, got %d",
            model->id(), (model->num_inputs() - 3) / 3, obstacles.size())));
  }
  ModelComparison comparison;
  comparison.model_id = model->id();
  comparison.pose = pose;
  comparison.obstacles = obstacles;
  comparison.width_px = options.render.width_px;
  absl::StatusOr<VehicleGeometry> vehicle = api::VehicleFromProto(
      model->spec().vehicle(), VehicleGeometry(), "spec.vehicle");
  if (!vehicle.ok()) return FailServer(options.flags.json, vehicle.status());
  comparison.vehicle = *vehicle;
  // An older model names its environment only beside its spec.
  v1::Environment env_proto = model->spec().environment();
  if (env_proto.name().empty() && env_proto.walls_size() == 0) {
    env_proto.set_name(model->environment());
  }
  absl::StatusOr<Environment> env =
      api::EnvironmentFromProto(env_proto, "spec.environment");
  if (!env.ok()) return FailServer(options.flags.json, env.status());
  comparison.environment = *std::move(env);
  MatrixXd outputs, jac;
  absl::Status status =
      QueryRows(options.flags, *stubs, *model,
                Eigen::Map<const RowMatrixXd>(row.data(), 1, row.size()), false,
                &outputs, &jac);
  if (!status.ok()) return FailServer(options.flags.json, status);
  comparison.model_readings.assign(outputs.data(),
                                   outputs.data() + outputs.size());
  absl::StatusOr<std::string> svg = RenderModelComparison(comparison);
  if (!svg.ok()) {
    return FailServer(options.flags.json,
                      absl::InternalError(absl::StrCat(
                          "model ", model->id(), " does not fit its vehicle: ",
                          svg.status().message())));
  }
  status = WriteOutput(options.render.output, *svg);
  return status.ok() ? 0 : FailUsage(options.flags.json, status);
}

}  // namespace

int RunRenderCommand(const RenderCommandOptions& options) {
  const bool remote = !options.model_id.empty();
  // Errors before any server work are printed as the offline ones are.
  auto fail = [&options, remote](absl::Status status) {
    return remote ? FailUsage(options.flags.json, std::move(status))
                  : FailOffline(options.flags.json, status);
  };
  if (remote && options.env_option->count() > 0) {
    return fail(absl::InvalidArgumentError(
        "render: --env and --model exclude each other (the model's "
        "environment is drawn)"));
  }
  if (!remote && options.env_option->count() == 0) {
    return fail(
        absl::InvalidArgumentError("render: --env is required (or --model)"));
  }
  RenderOptions render = options.render;
  if (!remote) {
    const absl::Status status = ResolveModelFlags(&render.model);
    if (!status.ok()) return fail(status);
  }
  absl::StatusOr<Pose> pose = ParsePose(options.pose_text, "--pose");
  if (!pose.ok()) return fail(pose.status());
  render.pose = *pose;
  for (const std::string& text : options.obstacle_texts) {
    absl::StatusOr<Pose> obstacle = ParsePose(text, "--obstacle");
    if (!obstacle.ok()) return fail(obstacle.status());
    render.obstacles.push_back(*obstacle);
  }
  if (remote) return RunModelRender(options, render.pose, render.obstacles);
  absl::StatusOr<std::string> svg = RenderScene(render);
  if (!svg.ok()) return fail(svg.status());
  const absl::Status status = WriteOutput(render.output, *svg);
  return status.ok() ? 0 : fail(status);
}

}  // namespace roboemu::client

// `roboemu render`: an SVG picture of a scene and its sensor beams; with
// --model, a trained model's readings (from the server) beside the
// analytical emulator's.
#ifndef ROBOEMU_CLIENT_RENDER_COMMAND_H_
#define ROBOEMU_CLIENT_RENDER_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "client/connection.h"
#include "client/model_flags.h"
#include "client/svg.h"
#include "core/base/geometry.h"
#include "core/world/environment.h"
#include "core/world/vehicle.h"

namespace roboemu::client {

struct RenderOptions {
  // Model parameters (resolved: see ResolveModelFlags).
  ModelFlags model;
  // "straight" or "l_shape".
  std::string env = "straight";
  // The main vehicle.
  Pose pose;
  // Obstructing vehicles.
  std::vector<Pose> obstacles;
  // Output path, "-" for stdout.
  std::string output = "-";
  // Document width in pixels.
  double width_px = 900;
};

// Parses "x,y,theta" (finite numbers). InvalidArgument names `flag`.
absl::StatusOr<Pose> ParsePose(absl::string_view text, absl::string_view flag);

// Returns the SVG document: walls, vehicles, one <line class="beam"> per
// sensor with a <title> "sensor i (face k): reading", and a legend.
absl::StatusOr<std::string> RenderScene(const RenderOptions& options);

// Draws the walls of `env` clipped to the box [lo_x, hi_x] x [lo_y, hi_y]
// as one "walls" group, each wall titled with its half-plane.
void DrawWalls(SvgWriter* svg, const Environment& env, double lo_x, double lo_y,
               double hi_x, double hi_y);

// Draws a vehicle body filled with `fill` and titled `title`, with its front
// axle and the axle centre.
void DrawVehicle(SvgWriter* svg, const VehicleGeometry& g, const Pose& pose,
                 const std::string& fill, absl::string_view title);

// A trained model's readings at one scene, for RenderModelComparison.
struct ModelComparison {
  std::string model_id;
  VehicleGeometry vehicle;  // the model's
  Environment environment;  // the model's
  Pose pose;
  std::vector<Pose> obstacles;
  std::vector<double> model_readings;  // one per sensor
  double width_px = 900;
};

// Returns the SVG document: walls, vehicles, per sensor a
// <line class="model-beam"> to the model's reading, a
// <line class="emulator-beam"> and a <circle class="emulator-reading"> at
// the analytical reading (each titled with both readings), and a legend.
// InvalidArgument when the readings do not match the vehicle's sensors.
absl::StatusOr<std::string> RenderModelComparison(
    const ModelComparison& comparison);

// Flag storage of `roboemu render`; must outlive parsing and running.
struct RenderCommandOptions {
  RenderOptions render;   // pose and obstacles are parsed from the texts
  std::string pose_text;  // --pose
  std::vector<std::string> obstacle_texts;  // --obstacle (each)
  std::string model_id;                     // --model: draw a remote model
  RemoteFlags flags;
  CLI::App* command = nullptr;        // set by AddRenderCommand
  CLI::Option* env_option = nullptr;  // --env (counted: --model excludes it)
};

// Registers `render` and its flags on `app`, bound to `options`.
void AddRenderCommand(CLI::App* app, RenderCommandOptions* options);

// Draws the scene (RenderScene, or with --model RenderModelComparison) and
// writes --output. Returns 0; 2 for a usage error (--env and --model
// together or neither, a bad pose, a model that is not a sensors emulator
// or takes another number of obstacles, an unwritable output); 1 for an
// error of the server or the connection.
int RunRenderCommand(const RenderCommandOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_RENDER_COMMAND_H_

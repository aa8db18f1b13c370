// `roboemu render`: an SVG picture of a scene and its sensor beams.
#ifndef ROBOEMU_CLIENT_RENDER_COMMAND_H_
#define ROBOEMU_CLIENT_RENDER_COMMAND_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "client/model_flags.h"
#include "client/svg.h"
#include "core/world/environment.h"
#include "core/base/geometry.h"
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
void DrawWalls(SvgWriter* svg, const Environment& env, double lo_x,
               double lo_y, double hi_x, double hi_y);

// Draws a vehicle body filled with `fill` and titled `title`, with its front
// axle and the axle centre.
void DrawVehicle(SvgWriter* svg, const VehicleGeometry& g, const Pose& pose,
                 const std::string& fill, absl::string_view title);

// Renders and writes options.output.
absl::Status RunRender(const RenderOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_RENDER_COMMAND_H_

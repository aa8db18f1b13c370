// The dashboard's scene picture: a sensors emulator's walls and vehicles,
// each sensor's exact beam (docs/model.md §4) and the network's reading of
// it. The CLI's richer renderer lives in client/, which the server does not
// link, so this is a small one of its own.
#ifndef ROBOEMU_SERVER_SCENE_SVG_H_
#define ROBOEMU_SERVER_SCENE_SVG_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/base/geometry.h"
#include "core/emulator/emulator_spec.h"

namespace roboemu::server {

// Returns a standalone SVG document (world y up) with groups "walls",
// "vehicles" and "beams": per sensor one <line class="beam exact"> and one
// <line class="beam network">, each with a <title> naming the sensor and
// the reading. `network` holds the network's readings in sensor order.
// FailedPrecondition for a dynamics emulator; InvalidArgument if `spec` is
// invalid or the counts of `obstacles` or `network` do not fit it.
absl::StatusOr<std::string> RenderSceneSvg(const EmulatorSpec& spec,
                                           const Pose& pose,
                                           const std::vector<Pose>& obstacles,
                                           absl::Span<const double> network);

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_SCENE_SVG_H_

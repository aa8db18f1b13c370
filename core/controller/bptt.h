// Back-propagation through time (docs/model.md §10): the cost of closed-loop
// rollouts of a batch of start scenes through a TrainingWorld, and its
// gradient with respect to the controller's weights through every step.
//
// Training rollout. At step k every vehicle reads (world readings, the
// scene's other vehicles as obstacles), its controller gives steer s, and
// the straight/turn choice of the exact mapping is relaxed:
//   sigma = 1 / (1 + exp(-(|s| - straight_below) / temperature)),
//   movement = (1 - sigma) M(1, +1, 0) + sigma M(1, sign(s), a),
// with a = |s| clamped to [kMinTurnAngle, max_steer] and M the world's
// movement. Then all poses update at once by the exact pose update of
// docs/model.md §5.
//
// Cost, the mean over scenes, vehicles and steps k = 0 ... K-1 of
//   lateral_weight   * H(a . p_{k+1} - b - lane_offset, lateral_knee)
// + heading_weight   * 2 (1 - cos(theta_{k+1} - lane_heading))
// + smoothness_weight * (s_k - s_{k-1})^2          (k >= 1)
// + proximity_weight * sum_j H(max(0, proximity_margin - r_kj),
//                              proximity_knee)
// + commitment_weight * 4 sigma_k (1 - sigma_k)
// + clearance_weight * sum_{pairs i < j} max(0, clearance_margin -
//                                            c_ij(P_{k+1}))^2,
// where (a, b) is the task's first wall and lane_offset = W/2 +
// right_wall_distance when the wall is on the right of the vehicle's lane,
// W/2 + left_wall_distance when on its left: each vehicle keeps the wall at
// its own distance, which settles the side two vehicles pass on. H is
// Huber's function, e^2 up to the knee and linear beyond it, so that a
// vehicle far off its lane or deep in a wall does not drown the gradient
// of the others. The
// readings r_kj go below zero inside an obstacle (docs/model.md §4), so a
// collision has a gradient. c_ij is the signed distance between the bodies
// of a scene's vehicles i and j (BodyClearance, core/controller/
// collision.h) at the poses the rollout integrates: unlike the readings it
// does not go through the sensor emulator, so its gradient with respect to
// the poses is exact. The commitment term keeps the steering out of
// the relaxation's middle: with the seed model every turn changes the
// heading by 0.045-0.049 (docs/model.md §5), so a fractional turn, which
// only the relaxation knows, would steer finely in training and not at all
// under the exact mapping.
#ifndef ROBOEMU_CORE_CONTROLLER_BPTT_H_
#define ROBOEMU_CORE_CONTROLLER_BPTT_H_

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/base/eigen.h"
#include "core/controller/controller.h"
#include "core/controller/task.h"
#include "core/controller/training_world.h"

namespace roboemu {

class ThreadPool;

// The turning branch of the relaxed mapping never goes below this angle,
// well above the straight threshold of docs/model.md §5.
inline constexpr double kMinTurnAngle = 1e-6;

struct RolloutCostOptions {
  // Side distances from the wall (metres), as the rule controller holds.
  double right_wall_distance = 1.0;
  double left_wall_distance = 2.5;
  double lateral_weight = 1.0;
  double heading_weight = 1.0;
  double smoothness_weight = 0.1;
  double proximity_weight = 10.0;
  double proximity_margin = 0.2;
  double commitment_weight = 0.05;
  // Body clearance between every two vehicles of a scene (metres).
  double clearance_weight = 0.0;
  double clearance_margin = 0.0;
  // Knees of the Huber terms (metres; 0 = quadratic throughout).
  double lateral_knee = 0.5;
  double proximity_knee = 0.2;
  // Width of the sigmoid relaxing the straight/turn choice (radians).
  double temperature = 0.005;
};

struct BpttOptions {
  // Steps K of a rollout; 0 = the task's.
  int steps = 0;
  // Truncated BPTT: when > 0, the gradient flows back through the poses at
  // most to the start of its window of this many steps (steps [0, w),
  // [w, 2w), ...); 0 = through all steps.
  int window = 0;
  // Scenes per chunk. Chunks are spread over the pool and their gradients
  // summed in chunk order, so results do not depend on the thread count.
  int chunk_scenes = 8;
  // At most this many threads of the pool (0 = all).
  int max_threads = 0;
  RolloutCostOptions cost;
};

// Returns OK or InvalidArgument naming the field, e.g.
// "bptt.window: must be >= 0, got -1".
absl::Status ValidateBpttOptions(const BpttOptions& options);

struct RolloutGradient {
  double cost = 0.0;
  VectorXd gradient;  // d cost / d weights, NetworkWeights layout
};

// Rolls `starts` out (see the file comment) and returns the cost and, when
// `with_gradient`, its gradient. `pool` (not owned) may be null. Returns
// InvalidArgument for invalid options, a controller whose inputs do not fit
// the world's readings, an empty batch or a scene with the wrong number of
// vehicles, and the world's errors.
absl::StatusOr<RolloutGradient> ComputeRolloutGradient(
    const Task& task, const TrainingWorld& world, const Controller& controller,
    absl::Span<const Scene> starts, const BpttOptions& options,
    ThreadPool* pool, bool with_gradient = true);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_BPTT_H_

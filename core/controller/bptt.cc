#include "core/controller/bptt.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/base/parallel_for.h"
#include "core/base/status_macros.h"
#include "core/controller/collision.h"
#include "core/controller/option_checks.h"
#include "core/controller/steering_policy.h"

namespace roboemu {
namespace {

// What one step of a chunk keeps for the backward pass; n = the chunk's
// vehicles (columns).
struct StepRecord {
  std::vector<Pose> poses;          // before the update
  MatrixXd readings;                // sensors x n
  std::vector<MatrixXd> jacobians;  // d readings / d scene pose, per column
  Controller::Tape tape;
  VectorXd steer;
  MatrixXd movement;    // 3 x n, relaxed
  MatrixXd d_movement;  // 3 x n, d movement / d steer
  VectorXd d_commit;    // d commitment cost / d steer
};

// Per-vehicle constants of the cost and the controller's inputs.
struct Lane {
  double heading = 0.0;
  double offset = 0.0;  // wanted a . p - b
};

// The whole batch's fixed data; `scale` = 1 / (scenes * vehicles * K).
struct Problem {
  const Task* task;
  const TrainingWorld* world;
  const Controller* controller;
  const BpttOptions* options;
  int steps;
  int vehicles;
  std::vector<Lane> lanes;
  bool has_wall;
  Wall wall;
  double scale;
  VectorXd straight;  // M(1, +1, 0)
};

double Sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

// Huber's function of `e` with knee `knee`: e^2 within it, 2 knee |e| -
// knee^2 beyond (knee <= 0: e^2 everywhere), and its derivative.
struct Huber {
  double value;
  double slope;
};
Huber HuberOf(double e, double knee) {
  if (knee <= 0.0 || std::abs(e) <= knee) return {e * e, 2.0 * e};
  return {knee * (2.0 * std::abs(e) - knee),
          e > 0.0 ? 2.0 * knee : -2.0 * knee};
}

// The forward pass of one step: readings, steering, relaxed movement, and
// the step's reading and smoothness costs (pose costs are added by the
// caller after the update).
absl::Status ForwardStep(const Problem& p, const std::vector<Pose>& poses,
                         const VectorXd* previous_steer, bool with_jacobians,
                         StepRecord* rec, double* cost) {
  const RolloutCostOptions& c = p.options->cost;
  const int n = static_cast<int>(poses.size());
  const int sensors = p.world->num_sensors();
  rec->poses = poses;
  RETURN_IF_ERROR(
      p.world->Readings(poses, p.vehicles, &rec->readings,
                        with_jacobians ? &rec->jacobians : nullptr));
  MatrixXd inputs(NumControllerInputs(sensors), n);
  for (int col = 0; col < n; ++col) {
    FillControllerInputs(
        absl::MakeConstSpan(rec->readings.col(col).data(), sensors),
        poses[col].theta, p.lanes[col % p.vehicles].heading, inputs.col(col));
  }
  rec->steer.resize(n);
  p.controller->Forward(inputs, &rec->tape, rec->steer);
  const double max_steer = p.task->dynamics.max_steer;
  std::vector<Control> turns(n);
  for (int col = 0; col < n; ++col) {
    const double s = rec->steer(col);
    turns[col] = {1, s >= 0.0 ? 1 : -1,
                  std::clamp(std::abs(s), kMinTurnAngle, max_steer)};
  }
  MatrixXd turn_movement, turn_slope;
  RETURN_IF_ERROR(p.world->Movements(turns, &turn_movement, &turn_slope));
  rec->movement.resize(3, n);
  rec->d_movement.resize(3, n);
  rec->d_commit.resize(n);
  double commit = 0.0;
  const double below = p.controller->options().straight_below;
  for (int col = 0; col < n; ++col) {
    const double s = rec->steer(col);
    const double sign = s >= 0.0 ? 1.0 : -1.0;
    const double sigma = Sigmoid((std::abs(s) - below) / c.temperature);
    const double d_sigma = sigma * (1.0 - sigma) / c.temperature * sign;
    const bool inside = std::abs(s) > kMinTurnAngle && std::abs(s) < max_steer;
    rec->movement.col(col) =
        (1.0 - sigma) * p.straight + sigma * turn_movement.col(col);
    rec->d_movement.col(col) = d_sigma * (turn_movement.col(col) - p.straight);
    if (inside) rec->d_movement.col(col) += sigma * sign * turn_slope.col(col);
    // 4 sigma (1 - sigma): 1 halfway between straight and turn, 0 at either.
    commit += 4.0 * sigma * (1.0 - sigma);
    rec->d_commit(col) =
        p.scale * c.commitment_weight * 4.0 * (1.0 - 2.0 * sigma) * d_sigma;
  }
  double sum = c.commitment_weight * commit;
  for (int col = 0; col < n; ++col) {
    for (int j = 0; j < sensors; ++j) {
      const double gap =
          std::max(0.0, c.proximity_margin - rec->readings(j, col));
      sum += c.proximity_weight * HuberOf(gap, c.proximity_knee).value;
    }
    if (previous_steer != nullptr) {
      const double ds = rec->steer(col) - (*previous_steer)(col);
      sum += c.smoothness_weight * ds * ds;
    }
  }
  *cost += p.scale * sum;
  return absl::OkStatus();
}

// The clearance terms at `poses` (unscaled), adding their gradient to the
// 3 x n `adjoint` when it is non-null.
double ClearanceCost(const Problem& p, const std::vector<Pose>& poses,
                     MatrixXd* adjoint) {
  const RolloutCostOptions& c = p.options->cost;
  if (c.clearance_weight <= 0.0) return 0.0;
  // Bodies whose centres are farther apart than the margin plus twice the
  // body's circumradius are beyond the margin: the term is 0 there.
  const VehicleGeometry& g = p.task->vehicle;
  const double centre = 0.5 * (g.dist_axle_front - g.dist_axle_rear);
  const double reach =
      c.clearance_margin +
      std::hypot(g.dist_axle_front + g.dist_axle_rear, g.width);
  auto centre_of = [&](const Pose& q) {
    return Vec2{q.x + centre * std::cos(q.theta),
                q.y + centre * std::sin(q.theta)};
  };
  double sum = 0.0;
  for (int first = 0; first < static_cast<int>(poses.size());
       first += p.vehicles) {
    for (int i = first; i < first + p.vehicles; ++i) {
      for (int j = i + 1; j < first + p.vehicles; ++j) {
        const Vec2 apart = centre_of(poses[i]) - centre_of(poses[j]);
        if (Dot(apart, apart) > reach * reach) continue;
        double d_i[3], d_j[3];
        const bool with_gradient = adjoint != nullptr;
        const double gap =
            c.clearance_margin - BodyClearance(g, poses[i], poses[j],
                                               with_gradient ? d_i : nullptr,
                                               with_gradient ? d_j : nullptr);
        if (gap <= 0.0) continue;
        sum += c.clearance_weight * gap * gap;
        if (adjoint == nullptr) continue;
        const double slope = -2.0 * p.scale * c.clearance_weight * gap;
        for (int r = 0; r < 3; ++r) {
          (*adjoint)(r, i) += slope * d_i[r];
          (*adjoint)(r, j) += slope * d_j[r];
        }
      }
    }
  }
  return sum;
}

// Adds the pose cost at `poses` (after an update) to *cost and, when
// `adjoint` is non-null, its gradient to the 3 x n adjoint.
void PoseCost(const Problem& p, const std::vector<Pose>& poses, double* cost,
              MatrixXd* adjoint) {
  const RolloutCostOptions& c = p.options->cost;
  double sum = 0.0;
  for (int col = 0; col < static_cast<int>(poses.size()); ++col) {
    const Lane& lane = p.lanes[col % p.vehicles];
    const Pose& q = poses[col];
    const double turn = q.theta - lane.heading;
    sum += c.heading_weight * 2.0 * (1.0 - std::cos(turn));
    double d = 0.0;
    if (p.has_wall) {
      d = Dot(p.wall.normal, {q.x, q.y}) - p.wall.offset - lane.offset;
      sum += c.lateral_weight * HuberOf(d, c.lateral_knee).value;
    }
    if (adjoint != nullptr) {
      const double g =
          p.scale * c.lateral_weight * HuberOf(d, c.lateral_knee).slope;
      (*adjoint)(0, col) += g * p.wall.normal.x;
      (*adjoint)(1, col) += g * p.wall.normal.y;
      (*adjoint)(2, col) += p.scale * c.heading_weight * 2.0 * std::sin(turn);
    }
  }
  sum += ClearanceCost(p, poses, adjoint);
  *cost += p.scale * sum;
}

std::vector<Pose> Advance(const std::vector<Pose>& poses,
                          const MatrixXd& movement) {
  std::vector<Pose> next(poses.size());
  for (size_t col = 0; col < poses.size(); ++col) {
    next[col] = StepPose(
        poses[col], {movement(0, col), movement(1, col), movement(2, col)});
  }
  return next;
}

// The backward pass over a chunk's records; `final_poses` are P_K.
void Backward(const Problem& p, const std::vector<StepRecord>& records,
              const std::vector<Pose>& final_poses, VectorXd* gradient) {
  const RolloutCostOptions& c = p.options->cost;
  const int n = static_cast<int>(final_poses.size());
  const int sensors = p.world->num_sensors();
  const int window = p.options->window;
  MatrixXd adjoint = MatrixXd::Zero(3, n);  // d cost / d P_{k+1}
  MatrixXd earlier(3, n);                   // d cost / d P_k
  VectorXd d_steer(n);
  MatrixXd d_inputs;
  double unused = 0.0;
  for (int k = p.steps - 1; k >= 0; --k) {
    const StepRecord& rec = records[k];
    PoseCost(p, k + 1 < p.steps ? records[k + 1].poses : final_poses, &unused,
             &adjoint);
    // Through the pose update x' = x + f cos t - l sin t,
    // y' = y + f sin t + l cos t, theta' = theta + dtheta.
    earlier = adjoint;
    for (int col = 0; col < n; ++col) {
      const double t = rec.poses[col].theta;
      const double ct = std::cos(t), st = std::sin(t);
      const double f = rec.movement(0, col), l = rec.movement(1, col);
      const double ax = adjoint(0, col), ay = adjoint(1, col);
      earlier(2, col) += ax * (-f * st - l * ct) + ay * (f * ct - l * st);
      // d cost / d (forward, left, dtheta).
      d_steer(col) = (ax * ct + ay * st) * rec.d_movement(0, col) +
                     (-ax * st + ay * ct) * rec.d_movement(1, col) +
                     adjoint(2, col) * rec.d_movement(2, col) +
                     rec.d_commit(col);
      const double smooth = p.scale * c.smoothness_weight * 2.0;
      if (k >= 1) {
        d_steer(col) += smooth * (rec.steer(col) - records[k - 1].steer(col));
      }
      if (k + 1 < p.steps) {
        d_steer(col) -= smooth * (records[k + 1].steer(col) - rec.steer(col));
      }
    }
    p.controller->Backward(rec.tape, d_steer, *gradient, &d_inputs);
    for (int col = 0; col < n; ++col) {
      const int first = col - col % p.vehicles;
      const double rel =
          p.lanes[col % p.vehicles].heading - rec.poses[col].theta;
      // lane_cos = cos(rel), lane_sin = sin(rel), d rel / d theta = -1.
      earlier(2, col) += d_inputs(sensors, col) * std::sin(rel) -
                         d_inputs(sensors + 1, col) * std::cos(rel);
      VectorXd d_readings = d_inputs.col(col).head(sensors);
      for (int j = 0; j < sensors; ++j) {
        const double gap =
            std::max(0.0, c.proximity_margin - rec.readings(j, col));
        d_readings(j) -=
            p.scale * c.proximity_weight * HuberOf(gap, c.proximity_knee).slope;
      }
      const VectorXd d_scene = rec.jacobians[col].transpose() * d_readings;
      for (int v = 0; v < p.vehicles; ++v) {
        earlier.col(first + v) += d_scene.segment<3>(3 * v);
      }
    }
    adjoint = earlier;
    if (window > 0 && k % window == 0) adjoint.setZero();
  }
}

// Rolls one chunk out; adds its cost to *cost and, when `gradient` is
// non-null, its gradient.
absl::Status RunChunk(const Problem& p, absl::Span<const Scene> starts,
                      double* cost, VectorXd* gradient) {
  std::vector<Pose> poses;
  for (const Scene& scene : starts) {
    poses.insert(poses.end(), scene.begin(), scene.end());
  }
  const bool with_gradient = gradient != nullptr;
  std::vector<StepRecord> records(with_gradient ? p.steps : 2);
  for (int k = 0; k < p.steps; ++k) {
    StepRecord& rec = records[with_gradient ? k : k % 2];
    const VectorXd* previous = nullptr;
    if (k > 0) previous = &records[with_gradient ? k - 1 : (k - 1) % 2].steer;
    RETURN_IF_ERROR(ForwardStep(p, poses, previous, with_gradient, &rec, cost));
    poses = Advance(poses, rec.movement);
    PoseCost(p, poses, cost, nullptr);
  }
  if (with_gradient) Backward(p, records, poses, gradient);
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateBpttOptions(const BpttOptions& o) {
  auto bad = [](const char* field, const char* rule, double v) {
    return absl::InvalidArgumentError(
        absl::StrFormat("bptt.%s: %s, got %g", field, rule, v));
  };
  if (o.steps < 0) return bad("steps", "must be >= 0", o.steps);
  if (o.window < 0) return bad("window", "must be >= 0", o.window);
  if (o.chunk_scenes < 1) {
    return bad("chunk_scenes", "must be >= 1", o.chunk_scenes);
  }
  const RolloutCostOptions& c = o.cost;
  RETURN_IF_ERROR(CheckFields("bptt.cost",
                              {{"right_wall_distance", c.right_wall_distance},
                               {"left_wall_distance", c.left_wall_distance},
                               {"lateral_weight", c.lateral_weight},
                               {"heading_weight", c.heading_weight},
                               {"smoothness_weight", c.smoothness_weight},
                               {"proximity_weight", c.proximity_weight},
                               {"proximity_margin", c.proximity_margin},
                               {"commitment_weight", c.commitment_weight},
                               {"clearance_weight", c.clearance_weight},
                               {"clearance_margin", c.clearance_margin},
                               {"lateral_knee", c.lateral_knee},
                               {"proximity_knee", c.proximity_knee}},
                              /*positive=*/false));
  RETURN_IF_ERROR(CheckFields("bptt.cost", {{"temperature", c.temperature}},
                              /*positive=*/true));
  return absl::OkStatus();
}

absl::StatusOr<RolloutGradient> ComputeRolloutGradient(
    const Task& task, const TrainingWorld& world, const Controller& controller,
    absl::Span<const Scene> starts, const BpttOptions& options,
    ThreadPool* pool, bool with_gradient) {
  RETURN_IF_ERROR(ValidateTask(task));
  RETURN_IF_ERROR(ValidateBpttOptions(options));
  if (controller.num_inputs() != NumControllerInputs(world.num_sensors())) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "bptt.controller: must have %d inputs for %d readings, got %d",
        NumControllerInputs(world.num_sensors()), world.num_sensors(),
        controller.num_inputs()));
  }
  if (starts.empty()) {
    return absl::InvalidArgumentError("bptt.scenes: must not be empty");
  }
  Problem p;
  p.task = &task;
  p.world = &world;
  p.controller = &controller;
  p.options = &options;
  p.steps = options.steps > 0 ? options.steps : task.steps;
  p.vehicles = static_cast<int>(task.vehicles.size());
  for (size_t s = 0; s < starts.size(); ++s) {
    if (static_cast<int>(starts[s].size()) != p.vehicles) {
      return absl::InvalidArgumentError(
          absl::StrFormat("bptt.scenes[%d]: must hold %d vehicles, got %d", s,
                          p.vehicles, starts[s].size()));
    }
  }
  p.has_wall = !task.environment.walls.empty();
  if (p.has_wall) p.wall = task.environment.walls[0];
  for (const TaskVehicle& v : task.vehicles) {
    // The wall is on the lane's right when its normal points to the lane's
    // left, (-sin h, cos h).
    const double h = v.lane_heading;
    const bool right = Dot(p.wall.normal, {-std::sin(h), std::cos(h)}) > 0.0;
    p.lanes.push_back({h, 0.5 * task.vehicle.width +
                              (right ? options.cost.right_wall_distance
                                     : options.cost.left_wall_distance)});
  }
  p.scale = 1.0 / (static_cast<double>(starts.size()) * p.vehicles * p.steps);
  MatrixXd straight, unused;
  const Control go_straight{1, 1, 0.0};
  RETURN_IF_ERROR(world.Movements({&go_straight, 1}, &straight, &unused));
  p.straight = straight.col(0);

  const int total = static_cast<int>(starts.size());
  const int chunks = (total + options.chunk_scenes - 1) / options.chunk_scenes;
  std::vector<double> costs(chunks, 0.0);
  std::vector<VectorXd> gradients(with_gradient ? chunks : 0,
                                  VectorXd::Zero(controller.num_parameters()));
  std::vector<absl::Status> statuses(chunks);
  ParallelFor(
      pool, chunks,
      [&](int chunk) {
        const int begin = chunk * options.chunk_scenes;
        const int end = std::min(total, begin + options.chunk_scenes);
        statuses[chunk] =
            RunChunk(p, starts.subspan(begin, end - begin), &costs[chunk],
                     with_gradient ? &gradients[chunk] : nullptr);
      },
      options.max_threads);
  RolloutGradient result;
  result.gradient = VectorXd::Zero(controller.num_parameters());
  for (int chunk = 0; chunk < chunks; ++chunk) {
    RETURN_IF_ERROR(statuses[chunk]);
    result.cost += costs[chunk];
    if (with_gradient) result.gradient += gradients[chunk];
  }
  return result;
}

}  // namespace roboemu

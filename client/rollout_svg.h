// Pictures of closed-loop controller rollouts (docs/model.md §10): the
// walls, each vehicle's path and its body every few steps, collisions
// marked; and an animated (SMIL) picture of one scene.
#ifndef ROBOEMU_CLIENT_ROLLOUT_SVG_H_
#define ROBOEMU_CLIENT_ROLLOUT_SVG_H_

#include <string>
#include <vector>

#include "core/controller/task.h"

namespace roboemu::client {

// Every trajectory over the task's walls, one colour per scene: paths as
// polylines (class "path"), bodies every `body_every` steps (class
// "body"), a red ring (class "collision") where a vehicle first collides.
std::string RolloutSvg(const Task& task,
                       const std::vector<Trajectory>& trajectories,
                       int body_every = 10);

// One trajectory with each vehicle's body moving along its path (an
// <animate> of its points, `seconds_per_step` a step), the paths drawn
// faintly beneath.
std::string AnimatedRolloutSvg(const Task& task, const Trajectory& trajectory,
                               double seconds_per_step = 0.1);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_ROLLOUT_SVG_H_

// A trained emulator: a spec plus the weights of its network, queried in
// physical units (SPEC §6).
#ifndef ROBOEMU_CORE_TRAINED_EMULATOR_H_
#define ROBOEMU_CORE_TRAINED_EMULATOR_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/eigen.h"
#include "core/emulator_spec.h"
#include "core/scaling.h"
#include "core/trainer.h"

namespace roboemu {

// Immutable after Create and safe for concurrent queries from any number of
// threads (Query uses no member scratch space). Published as
// std::shared_ptr<const TrainedEmulator>.
class TrainedEmulator {
 public:
  // Returns InvalidArgument if the spec or the weights are invalid or their
  // shapes disagree.
  static absl::StatusOr<std::shared_ptr<const TrainedEmulator>> Create(
      EmulatorSpec spec, NetworkWeights network);

  const EmulatorSpec& spec() const { return spec_; }
  const NetworkWeights& network() const { return network_; }
  int num_inputs() const { return network_.num_inputs; }
  int num_outputs() const { return network_.num_outputs; }
  const LinearScaling& input_scaling() const { return input_scaling_; }
  const LinearScaling& output_scaling() const { return output_scaling_; }

  // inputs: one query per row, num_inputs columns, physical units; headings
  // are wrapped to [-pi, pi) first.
  // *outputs (non-null): rows x num_outputs, physical units.
  // jacobians (nullable): one num_outputs x num_inputs matrix per row,
  // d physical output / d physical input.
  // Returns InvalidArgument for a wrong width or a non-finite value (the
  // message names row and column).
  absl::Status Query(const Eigen::Ref<const MatrixXd>& inputs,
                     MatrixXd* outputs,
                     std::vector<MatrixXd>* jacobians) const;

  // Returns the versioned, portable text form. Version 1, one item per line
  // in this fixed order:
  //   roboemu-emulator 1
  //   name <C-escaped>            kind sensors|dynamics
  //   vehicle.width ... vehicle.rear_sensors    (SPEC §2 fields)
  //   environment.name <C-escaped>  environment.walls <n>
  //   wall <a.x> <a.y> <b>        (n lines)
  //   wall_thickness, num_obstacles, x, y, theta, obstacle_x, obstacle_y,
  //   obstacle_theta (ranges as "<lo> <hi>"), dynamics.dist_per_interval,
  //   dynamics.steering seed|ackermann, dynamics.steer_scale,
  //   dynamics.wheelbase, dynamics.max_steer, dynamics.vehicle_width,
  //   zero_angle_probability, network.num_inputs, network.hidden_units,
  //   network.num_outputs
  //   weights <count>             then one weight per line (NetworkWeights
  //                               layout: W1, b1, W2, b2, column-major)
  //   checksum <16 hex digits>    FNV-1a 64 of every byte before this line
  // Every double is a C99 hex float ("%a"), so Parse gives back exactly the
  // same bits on any platform.
  std::string Serialize() const;
  // Returns DataLoss for corrupt or truncated text, InvalidArgument for a
  // well-formed but invalid spec or network.
  static absl::StatusOr<std::shared_ptr<const TrainedEmulator>> Parse(
      absl::string_view text);

 private:
  TrainedEmulator(EmulatorSpec spec, NetworkWeights network,
                  LinearScaling input_scaling, LinearScaling output_scaling);

  // Constant after construction.
  EmulatorSpec spec_;
  NetworkWeights network_;
  LinearScaling input_scaling_;
  LinearScaling output_scaling_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_TRAINED_EMULATOR_H_

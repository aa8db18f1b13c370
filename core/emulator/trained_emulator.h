// A trained emulator: a spec, the encoding of its inputs
// (core/emulator/encoding.h) and the weights of its network, queried in
// physical units (docs/model.md §6).
#ifndef ROBOEMU_CORE_EMULATOR_TRAINED_EMULATOR_H_
#define ROBOEMU_CORE_EMULATOR_TRAINED_EMULATOR_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/base/eigen.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/encoding.h"
#include "core/emulator/scaling.h"
#include "core/training/trainer.h"

namespace roboemu {

// Immutable after Create and safe for concurrent queries from any number of
// threads (Query uses no member scratch space). Published as
// std::shared_ptr<const TrainedEmulator>.
class TrainedEmulator {
 public:
  // Longest metadata() accepted.
  static constexpr int kMaxMetadataBytes = 1 << 20;

  // Returns InvalidArgument if the spec, the encoding or the weights are
  // invalid or the network's shape does not fit them (its inputs and outputs
  // are FeatureEncoder's num_features and num_network_outputs), or if
  // `metadata` is not valid UTF-8 of at most kMaxMetadataBytes bytes.
  // `metadata` is opaque to core: kept, written by Serialize() and read back
  // by Parse(), never interpreted.
  static absl::StatusOr<std::shared_ptr<const TrainedEmulator>> Create(
      EmulatorSpec spec, const EmulatorEncoding& encoding,
      NetworkWeights network, std::string metadata = std::string());
  // The seed's encoding, no metadata.
  static absl::StatusOr<std::shared_ptr<const TrainedEmulator>> Create(
      EmulatorSpec spec, NetworkWeights network);

  // Returns a copy of this emulator whose metadata is `metadata` (same
  // errors as Create).
  absl::StatusOr<std::shared_ptr<const TrainedEmulator>> WithMetadata(
      std::string metadata) const;

  const EmulatorSpec& spec() const { return spec_; }
  const EmulatorEncoding& encoding() const { return encoder_.encoding(); }
  const NetworkWeights& network() const { return network_; }
  // The opaque UTF-8 string given to Create (empty if none).
  const std::string& metadata() const { return metadata_; }
  // Physical, vehicle-level query widths (the network's own are in
  // network()).
  int num_inputs() const { return encoder_.num_inputs(); }
  int num_outputs() const { return num_outputs_; }
  // Of the physical vehicle-level inputs and outputs.
  const LinearScaling& input_scaling() const { return input_scaling_; }
  const LinearScaling& output_scaling() const { return output_scaling_; }

  // inputs: one query per row, num_inputs columns, physical units; headings
  // are wrapped to [-pi, pi) first. The same whatever the encoding.
  // *outputs (non-null): rows x num_outputs, physical units.
  // jacobians (nullable): one num_outputs x num_inputs matrix per row,
  // d physical output / d physical input, exact through the encoding.
  // A row's outputs and Jacobian depend on that row alone: the same bits
  // whatever the other rows of the call (EvaluateNetwork, core/nn/network.h).
  // Returns InvalidArgument for a wrong width or a non-finite value (the
  // message names row and column).
  absl::Status Query(const Eigen::Ref<const MatrixXd>& inputs,
                     MatrixXd* outputs, std::vector<MatrixXd>* jacobians) const;
  // Query with one column per query: `columns` is num_inputs x rows and
  // *outputs num_outputs x rows (the network's own layout, and a packed
  // answer's: no transposes). The same bits and errors as Query.
  absl::Status QueryColumns(const Eigen::Ref<const MatrixXd>& columns,
                            MatrixXd* outputs,
                            std::vector<MatrixXd>* jacobians) const;

  // Returns the portable text form, version 4 (docs/model-format.md
  // describes every line). One item per line in this fixed order:
  //   roboemu-emulator 4
  //   name <C-escaped>            kind sensors|dynamics
  //   vehicle.width ... vehicle.rear_sensors    (docs/model.md §2 fields)
  //   environment.name <C-escaped>  environment.walls <n>
  //   wall <a.x> <a.y> <b>        (n lines)
  //   wall_thickness, num_obstacles, x, y, theta, obstacle_x, obstacle_y,
  //   obstacle_theta (ranges as "<lo> <hi>"), dynamics.dist_per_interval,
  //   dynamics.steering seed|ackermann, dynamics.steer_scale,
  //   dynamics.wheelbase, dynamics.max_steer, dynamics.vehicle_width,
  //   zero_angle_probability,
  //   encoding.form whole_vehicle|per_sensor|per_sensor_split,
  //   encoding.heading_cos_sin,
  //   encoding.relative_obstacles, encoding.straight_flag,
  //   encoding.wall_flags, encoding.obstacle_flags (each 0|1),
  //   network.num_inputs, network.hidden_units, network.hidden_layers,
  //   network.num_outputs
  //   weights <count>             then one weight per line (NetworkWeights
  //                               layout, column-major)
  //   metadata <bytes>            only if metadata() is not empty: then the
  //   <metadata>                  metadata's bytes and a newline
  //   checksum <16 hex digits>    FNV-1a 64 (offset basis
  //                               14695981039346656037, prime
  //                               1099511628211) of every byte before it
  // Every double is a C99 hex float ("%a"), so Parse gives back exactly the
  // same bits on any platform.
  std::string Serialize() const;
  // Reads versions 1 to 4. Versions 1 to 3 (written before version 4: no
  // metadata, a checksum from the offset basis 1469598103934665603) give
  // back the same spec, encoding and weights, bit for bit; Serialize() then
  // writes them as version 4. Returns DataLoss for corrupt or truncated
  // text, InvalidArgument for a well-formed but invalid spec, network or
  // metadata.
  static absl::StatusOr<std::shared_ptr<const TrainedEmulator>> Parse(
      absl::string_view text);

 private:
  TrainedEmulator(EmulatorSpec spec, FeatureEncoder encoder,
                  NetworkWeights network, LinearScaling input_scaling,
                  LinearScaling output_scaling, std::string metadata);

  // The generic path of Query through the encoder (the seed's encoding
  // keeps the original arithmetic, bit for bit).
  void QueryEncoded(const MatrixXd& physical_in, MatrixXd* outputs,
                    std::vector<MatrixXd>* jacobians) const;

  // Constant after construction.
  EmulatorSpec spec_;
  FeatureEncoder encoder_;
  int num_outputs_;
  NetworkWeights network_;
  LinearScaling input_scaling_;
  LinearScaling output_scaling_;
  std::string metadata_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_EMULATOR_TRAINED_EMULATOR_H_

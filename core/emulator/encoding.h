// How an emulator's physical inputs reach its network: the form of
// the network (one whole-vehicle network or one shared per-sensor network)
// and the encoding of headings, obstructing vehicles and the dynamics' jump.
//
// Whatever the encoding, an emulator is queried with the same physical,
// vehicle-level inputs and returns the same vehicle-level outputs; the
// encoding only changes the network's features (all scaled to [-1, 1] from
// their exact ranges) and, for the per-sensor form, what one network
// evaluation computes.
#ifndef ROBOEMU_CORE_EMULATOR_ENCODING_H_
#define ROBOEMU_CORE_EMULATOR_ENCODING_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/base/eigen.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/scaling.h"
#include "core/world/vehicle.h"

namespace roboemu {

enum class EmulatorForm {
  // The seed's: one network, the vehicle pose (and obstacles) in, every
  // reading out.
  kWholeVehicle,
  // One small shared network evaluated once per sensor on that sensor's
  // world position and beam direction, giving that sensor's reading: every
  // vehicle pattern teaches it num_sensors times. Sensors emulators only.
  kPerSensor,
  // The per-sensor network with two outputs per beam: its reading among the
  // walls alone and among the obstructing vehicles alone, combined by
  // docs/model.md §4's order (CombineSplitReadings, core/world/sensors.h)
  // into the reading. Each of the two is smoother than their combination:
  // a vehicle's edges and a wall's edge no longer meet in one function.
  // Sensors emulators with obstructing vehicles only.
  kPerSensorSplit,
};

// True for kPerSensor and kPerSensorSplit: one network column per sensor.
bool IsPerSensorForm(EmulatorForm form);

// The defaults are the seed's encoding, so every existing job, preset and
// stored model behaves exactly as before.
struct EmulatorEncoding {
  EmulatorForm form = EmulatorForm::kWholeVehicle;
  // Sensors: headings (and beam directions) enter as (cos, sin) instead of
  // a linear angle, which jumps at +/-pi.
  bool heading_cos_sin = false;
  // Sensors: each obstructing vehicle's pose enters relative to the main
  // vehicle, in its body frame (du, dv, cos, sin of the heading
  // difference); per-sensor form: relative to the sensor in its beam frame
  // (along, across, cos, sin of the heading relative to the beam). Without
  // it the obstacle's world pose enters.
  bool relative_obstacles = false;
  // Dynamics: an extra input, +1 when angle < kStraightAngleThreshold
  // (straight motion, docs/model.md §5) else -1, so the jump at angle 0 is not
  // asked of a smooth function.
  bool straight_flag = false;
  // Sensors, per-sensor form: one extra input per wall, +1 when the beam
  // points into that wall (a . u < -eps, docs/model.md §4) else -1. A beam
  // inside a wall jumps from -R to +R as it turns past parallel; with the flag
  // each side of that jump is a continuous function.
  bool wall_flags = false;
  // Sensors, per-sensor form: eight extra inputs per obstructing vehicle,
  // each +1 or -1: for each of its four corners (VehicleCorners order),
  // whether it lies left of the beam's line; for each of its four sides
  // (rear, front, right, left), whether the sensor is strictly on the
  // inner side. A beam grazing a corner jumps between a distance and R, and
  // a sensor leaving a vehicle from minus a chord to a distance; with the
  // flags each of those jumps is an input.
  bool obstacle_flags = false;
};

bool operator==(const EmulatorEncoding& a, const EmulatorEncoding& b);
inline bool operator!=(const EmulatorEncoding& a, const EmulatorEncoding& b) {
  return !(a == b);
}

// True for the default (seed) encoding.
bool IsSeedEncoding(const EmulatorEncoding& encoding);

// "whole_vehicle" | "per_sensor" | "per_sensor_split".
const char* EmulatorFormName(EmulatorForm form);

// A short human-readable description, e.g. "per-sensor, cos/sin headings,
// relative obstacles"; "seed encoding" for the default.
std::string DescribeEncoding(const EmulatorEncoding& encoding);

// Returns OK if `encoding` applies to `spec` (a valid spec), else
// InvalidArgument naming the field, e.g. "encoding.straight_flag: only for
// dynamics emulators".
absl::Status ValidateEncoding(const EmulatorSpec& spec,
                              const EmulatorEncoding& encoding);

// Maps vehicle-level physical inputs (NumInputs(spec) per scene) to the
// network's scaled features: one column per scene (whole-vehicle form) or
// one per sensor of each scene (per-sensor form, column scene * C + sensor).
// Immutable; thread-safe.
class FeatureEncoder {
 public:
  // Returns InvalidArgument for an invalid spec or encoding.
  static absl::StatusOr<FeatureEncoder> Create(
      const EmulatorSpec& spec, const EmulatorEncoding& encoding);

  const EmulatorEncoding& encoding() const { return encoding_; }
  // Physical inputs per scene.
  int num_inputs() const { return num_inputs_; }
  // Network inputs and outputs (per-sensor split form: the walls' and the
  // vehicles' scaled readings, in that order).
  int num_features() const { return scaling_.dims(); }
  int num_network_outputs() const { return num_network_outputs_; }
  // Feature columns per scene: 1, or the number of sensors.
  int columns_per_scene() const { return columns_per_scene_; }
  // Scaling of the raw features to [-1, 1].
  const LinearScaling& feature_scaling() const { return scaling_; }

  // physical: num_inputs x S (headings are wrapped first). Replaces
  // *features with num_features x (S * columns_per_scene) scaled features.
  void Encode(const Eigen::Ref<const MatrixXd>& physical,
              MatrixXd* features) const;
  // For one scene: resizes *jacobians to columns_per_scene matrices, each
  // num_features x num_inputs, d scaled feature / d physical input (the
  // flags, piecewise constant, have derivative 0).
  void EncodeJacobian(const Eigen::Ref<const VectorXd>& physical,
                      std::vector<MatrixXd>* jacobians) const;

 private:
  FeatureEncoder(const EmulatorSpec& spec, const EmulatorEncoding& encoding,
                 std::vector<Sensor> sensors, LinearScaling scaling);

  // Raw (unscaled) features of one column; `jacobian` (nullable,
  // num_features x num_inputs) receives d raw feature / d physical input.
  void RawColumn(const double* scene, int column, double* raw,
                 MatrixXd* jacobian) const;

  // Constant after construction.
  EmulatorSpec spec_;
  EmulatorEncoding encoding_;
  std::vector<Sensor> sensors_;  // per-sensor form only
  LinearScaling scaling_;
  int num_inputs_;
  int num_network_outputs_;
  int columns_per_scene_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_EMULATOR_ENCODING_H_

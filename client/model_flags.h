// Command-line flags for the model parameters (docs/model.md §2, §5),
// shared by the offline subcommands and the server-backed ones.
#ifndef ROBOEMU_CLIENT_MODEL_FLAGS_H_
#define ROBOEMU_CLIENT_MODEL_FLAGS_H_

#include <CLI/CLI.hpp>
#include <string>

#include "absl/status/status.h"
#include "core/emulator/emulator_spec.h"
#include "core/world/dynamics.h"
#include "core/world/vehicle.h"

namespace roboemu::client {

// Flag values; the defaults are docs/model.md's defaults of the core structs.
struct ModelFlags {
  VehicleGeometry vehicle;
  double wall_thickness = EmulatorSpec().wall_thickness;
  DynamicsOptions dynamics;
  std::string steering = "seed";  // "seed" | "ackermann"
};

// Registers --vehicle-width --dist-axle-rear --dist-axle-front
// --sensor-range --wall-thickness --right-sensors --left-sensors
// --front-sensors --rear-sensors on `app`, bound to `flags` (not owned;
// must outlive parsing).
void AddGeometryFlags(CLI::App* app, ModelFlags* flags);

// Registers --dist-per-interval --steering --steer-scale --wheelbase
// --max-steer (and --vehicle-width unless AddGeometryFlags did).
void AddDynamicsFlags(CLI::App* app, ModelFlags* flags);

// After parsing: sets dynamics.steering and dynamics.vehicle_width from the
// other flags and validates the vehicle and the dynamics. Returns
// InvalidArgument naming the field.
absl::Status ResolveModelFlags(ModelFlags* flags);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_MODEL_FLAGS_H_

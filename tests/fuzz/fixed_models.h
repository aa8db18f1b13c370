// Small trained-looking emulators built without training, for the fuzz
// targets and their corpus generator: the standard specs with deterministic
// weights, so every run of a target queries the same models.
#ifndef ROBOEMU_TESTS_FUZZ_FIXED_MODELS_H_
#define ROBOEMU_TESTS_FUZZ_FIXED_MODELS_H_

#include <memory>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/emulator/encoding.h"
#include "core/emulator/trained_emulator.h"

namespace roboemu::fuzz {

// Returns the standard emulator `name` ("en1", "en3", "dyn1", ...) with
// `hidden_units` hidden units in each of `hidden_layers` layers, inputs
// encoded by `encoding`, and weights drawn from a fixed seed.
absl::StatusOr<std::shared_ptr<const TrainedEmulator>> FixedEmulator(
    absl::string_view name, int hidden_units,
    const EmulatorEncoding& encoding = {}, int hidden_layers = 1);

}  // namespace roboemu::fuzz

#endif  // ROBOEMU_TESTS_FUZZ_FIXED_MODELS_H_

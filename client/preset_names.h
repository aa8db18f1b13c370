// The --preset flag of `train` and `sweep`: a preset of docs/model.md §8.
#ifndef ROBOEMU_CLIENT_PRESET_NAMES_H_
#define ROBOEMU_CLIENT_PRESET_NAMES_H_

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/emulator/presets.h"

namespace roboemu::client {

// Returns the preset called `name`, or InvalidArgument naming `flag` and
// the known presets ("--preset: must be one of en1v1, ..., got \"nope\""),
// the code the server answers for the same mistake.
absl::StatusOr<Preset> PresetFromFlag(absl::string_view name,
                                      absl::string_view flag);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_PRESET_NAMES_H_

#include "client/preset_names.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace roboemu::client {

absl::StatusOr<Preset> PresetFromFlag(absl::string_view name,
                                      absl::string_view flag) {
  absl::StatusOr<Preset> preset = FindPreset(name);
  if (preset.ok()) return preset;
  std::vector<std::string> names;
  for (const Preset& p : AllPresets()) names.push_back(p.name);
  return absl::InvalidArgumentError(absl::StrCat(flag, ": must be one of ",
                                                 absl::StrJoin(names, ", "),
                                                 ", got \"", name, "\""));
}

}  // namespace roboemu::client

#include "client/encoding_names.h"

#include <iterator>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace roboemu::client {
namespace {

// The tokens of an encoding name, in canonical order.
constexpr const char* kEncodingTokens[] = {
    "per_sensor",    "per_sensor_split", "cos_sin",       "relative",
    "straight_flag", "wall_flags",       "obstacle_flags"};
constexpr int kNumEncodingTokens = 7;

}  // namespace

std::vector<std::string> EncodingTokens() {
  return std::vector<std::string>(std::begin(kEncodingTokens),
                                  std::end(kEncodingTokens));
}

absl::StatusOr<v1::EmulatorEncoding> ParseEncodingName(absl::string_view item,
                                                       absl::string_view flag) {
  const std::string allowed =
      absl::StrCat("\"seed\" or a '+'-joined set of ",
                   absl::StrJoin(EncodingTokens(), ", "));
  bool set[kNumEncodingTokens] = {};
  if (item != "seed") {
    for (absl::string_view token : absl::StrSplit(item, '+')) {
      if (token.empty()) {
        return absl::InvalidArgumentError(
            absl::StrCat(flag, ": empty token in \"", item,
                         "\" (an encoding is ", allowed, ")"));
      }
      int k = 0;
      while (k < kNumEncodingTokens && token != kEncodingTokens[k]) ++k;
      if (k == kNumEncodingTokens) {
        return absl::InvalidArgumentError(
            absl::StrCat(flag, ": unknown token \"", token, "\" in \"", item,
                         "\" (an encoding is ", allowed, ")"));
      }
      if (set[k]) {
        return absl::InvalidArgumentError(
            absl::StrCat(flag, ": repeated token \"", token, "\" in \"", item,
                         "\" (an encoding is ", allowed, ")"));
      }
      set[k] = true;
    }
  }
  if (set[0] && set[1]) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, ": \"", item,
                     "\" names two forms, per_sensor and per_sensor_split"));
  }
  // Every field set, false included: the encoding is exactly the named one,
  // whatever the preset's.
  v1::EmulatorEncoding e;
  e.set_form(set[0]   ? v1::EMULATOR_FORM_PER_SENSOR
             : set[1] ? v1::EMULATOR_FORM_PER_SENSOR_SPLIT
                      : v1::EMULATOR_FORM_WHOLE_VEHICLE);
  e.set_heading_cos_sin(set[2]);
  e.set_relative_obstacles(set[3]);
  e.set_straight_flag(set[4]);
  e.set_wall_flags(set[5]);
  e.set_obstacle_flags(set[6]);
  return e;
}

std::string EncodingName(const v1::EmulatorEncoding& e) {
  std::vector<std::string> tokens;
  if (e.form() == v1::EMULATOR_FORM_PER_SENSOR) tokens.push_back("per_sensor");
  if (e.form() == v1::EMULATOR_FORM_PER_SENSOR_SPLIT) {
    tokens.push_back("per_sensor_split");
  }
  if (e.heading_cos_sin()) tokens.push_back("cos_sin");
  if (e.relative_obstacles()) tokens.push_back("relative");
  if (e.straight_flag()) tokens.push_back("straight_flag");
  if (e.wall_flags()) tokens.push_back("wall_flags");
  if (e.obstacle_flags()) tokens.push_back("obstacle_flags");
  return tokens.empty() ? "seed" : absl::StrJoin(tokens, "+");
}

}  // namespace roboemu::client

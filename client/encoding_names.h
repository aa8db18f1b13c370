// The CLI's names of input encodings (`train --encoding`, `sweep
// --encodings`): "seed" or '+'-joined tokens, e.g.
// "per_sensor+cos_sin+relative+wall_flags+obstacle_flags".
#ifndef ROBOEMU_CLIENT_ENCODING_NAMES_H_
#define ROBOEMU_CLIENT_ENCODING_NAMES_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "roboemu/v1/types.pb.h"

namespace roboemu::client {

// The tokens in canonical order: per_sensor, per_sensor_split, cos_sin,
// relative, straight_flag, wall_flags, obstacle_flags (v1::EmulatorEncoding's
// form = PER_SENSOR or PER_SENSOR_SPLIT, at most one of the two, and the
// fields of those names; relative = relative_obstacles, cos_sin =
// heading_cos_sin).
std::vector<std::string> EncodingTokens();

// "seed" (the seed's encoding) or a '+'-joined set of tokens, in any order.
// Every field of the result is set (false included), so the encoding is
// exactly the named one whatever the preset's. InvalidArgument
// "<flag>: ..." naming an unknown, empty or repeated token and the allowed
// ones, or both forms.
absl::StatusOr<v1::EmulatorEncoding> ParseEncodingName(absl::string_view item,
                                                       absl::string_view flag);

// The canonical name: the set tokens in the order of EncodingTokens()
// joined by '+', or "seed" when none is set.
std::string EncodingName(const v1::EmulatorEncoding& encoding);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_ENCODING_NAMES_H_

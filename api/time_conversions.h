// absl::Time <-> google.protobuf.Timestamp, at microsecond resolution.
#ifndef ROBOEMU_API_TIME_CONVERSIONS_H_
#define ROBOEMU_API_TIME_CONVERSIONS_H_

#include <google/protobuf/timestamp.pb.h>

#include "absl/time/time.h"

namespace roboemu::api {

// Leaves `proto` cleared for InfinitePast (unset) and InfiniteFuture.
void TimeToProto(absl::Time time, google::protobuf::Timestamp* proto);
// Returns InfinitePast for an unset (zero) timestamp.
absl::Time TimeFromProto(const google::protobuf::Timestamp& proto);

}  // namespace roboemu::api

#endif  // ROBOEMU_API_TIME_CONVERSIONS_H_

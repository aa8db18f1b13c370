#include "api/time_conversions.h"

#include <cstdint>

namespace roboemu::api {

void TimeToProto(absl::Time time, google::protobuf::Timestamp* proto) {
  proto->Clear();
  if (time == absl::InfinitePast() || time == absl::InfiniteFuture()) return;
  const int64_t micros = absl::ToUnixMicros(time);
  int64_t seconds = micros / 1000000;
  int64_t rest = micros % 1000000;
  if (rest < 0) {
    rest += 1000000;
    --seconds;
  }
  proto->set_seconds(seconds);
  proto->set_nanos(static_cast<int32_t>(rest * 1000));
}

absl::Time TimeFromProto(const google::protobuf::Timestamp& proto) {
  if (proto.seconds() == 0 && proto.nanos() == 0) return absl::InfinitePast();
  return absl::FromUnixSeconds(proto.seconds()) +
         absl::Nanoseconds(proto.nanos());
}

}  // namespace roboemu::api

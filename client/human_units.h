// Durations and sizes as people read them in the CLI's tables.
#ifndef ROBOEMU_CLIENT_HUMAN_UNITS_H_
#define ROBOEMU_CLIENT_HUMAN_UNITS_H_

#include <cstdint>
#include <string>

namespace roboemu::client {

// "7.2s" under a minute, then "4m05s", then "1h02m03s" (whole seconds).
std::string HumanDuration(double seconds);

// "512 B" under 1 KiB, then one decimal in the largest binary unit that
// keeps the value at least 1: "1.5 KiB", "12.0 MiB".
std::string HumanBytes(int64_t bytes);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_HUMAN_UNITS_H_

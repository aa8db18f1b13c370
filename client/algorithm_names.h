// The CLI's names of the training algorithms (--algorithm, --algorithms).
#ifndef ROBOEMU_CLIENT_ALGORITHM_NAMES_H_
#define ROBOEMU_CLIENT_ALGORITHM_NAMES_H_

#include <map>
#include <string>

#include "roboemu/v1/types.pb.h"

namespace roboemu::client {

// online_fresh, online_cycled, batch, rprop, adam, lm (and its long name
// levenberg_marquardt).
const std::map<std::string, v1::Algorithm>& AlgorithmNames();

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_ALGORITHM_NAMES_H_

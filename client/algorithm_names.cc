#include "client/algorithm_names.h"

namespace roboemu::client {

const std::map<std::string, v1::Algorithm>& AlgorithmNames() {
  static const auto* names = new std::map<std::string, v1::Algorithm>{
      {"online_fresh", v1::ALGORITHM_ONLINE_FRESH},
      {"online_cycled", v1::ALGORITHM_ONLINE_CYCLED},
      {"batch", v1::ALGORITHM_BATCH},
      {"rprop", v1::ALGORITHM_RPROP},
      {"adam", v1::ALGORITHM_ADAM},
      {"lm", v1::ALGORITHM_LEVENBERG_MARQUARDT},
      {"levenberg_marquardt", v1::ALGORITHM_LEVENBERG_MARQUARDT}};
  return *names;
}

}  // namespace roboemu::client

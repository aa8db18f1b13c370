#include "core/base/random.h"

#include <cmath>

#include "core/base/geometry.h"

namespace roboemu {

double StandardNormal(Rng& rng) {
  // 1 - U lies in (0, 1], so the log is finite.
  const double u1 = 1.0 - UniformUnit(rng);
  const double u2 = UniformUnit(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

}  // namespace roboemu

// Deterministic random draws. Each job owns one Rng seeded from its seed and
// never shares it across threads. Doubles are made from raw 64-bit draws here,
// not by <random>'s distributions, so results are the same with every
// standard library.
#ifndef ROBOEMU_CORE_BASE_RANDOM_H_
#define ROBOEMU_CORE_BASE_RANDOM_H_

#include <cstdint>
#include <random>

namespace roboemu {

using Rng = std::mt19937_64;

// Returns a double uniform in [0, 1) with 53 random bits.
inline double UniformUnit(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Returns a double uniform in [lo, hi).
inline double Uniform(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * UniformUnit(rng);
}

// Returns a standard normal draw (Box-Muller, one value per two draws).
double StandardNormal(Rng& rng);

}  // namespace roboemu

#endif  // ROBOEMU_CORE_BASE_RANDOM_H_

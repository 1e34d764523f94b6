// alm/explore/rng.hpp — the run's random numbers: one explicitly seeded generator, with distributions written out so
// that the same seed gives the same numbers with any standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace alm::explore {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  /// Uniform in [0, 1) from the top 53 bits.
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Normal(mean, std) by the Box-Muller transform (one value per call).
  double normal(double mean, double std) {
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    return mean + std * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 g_;
};

}  // namespace alm::explore

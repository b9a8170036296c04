// Measurement noise of a servo's position sensor: n(k) on each axis, Gaussian with standard deviation
// `std`, a function of (seed, k, axis) only. The servo's feedback and the controller above it read the
// same X(k) + n(k); a copied subsystem state (the oracle's) needs no generator to continue identically.
#pragma once

#include <cmath>
#include <cstdint>

namespace kbc {

struct SensorNoise {
  double std = 0.0;  // 0: a perfect sensor
  std::uint64_t seed = 1;

  bool active() const { return std > 0.0; }
  // n(k) on `axis`: Box-Muller on two uniforms drawn from a SplitMix64 hash of (seed, k, axis). The test
  // stays inline where the draw may not: a plant without noise pays a compare (the oracle steps it often).
  double at(long k, int axis) const { return active() ? draw(k, axis) : 0.0; }

 private:
  double draw(long k, int axis) const {
    const std::uint64_t key = seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(k) * 0xD1B54A32D192ED03ULL +
                              static_cast<std::uint64_t>(axis) * 0x8CB92BA72F3D8DD7ULL;
    const double u1 = 1.0 - uniform(mix(key)), u2 = uniform(mix(key ^ 0xA0761D6478BD642FULL));  // u1 in (0, 1]
    return std * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  static std::uint64_t mix(std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  static double uniform(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }  // [0, 1)
};

}  // namespace kbc

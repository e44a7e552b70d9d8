#pragma once
// Random draws computed by the project from a std::mt19937_64's integers. The engine's
// sequence is fixed by the C++ standard; std::uniform_real_distribution and
// std::normal_distribution are not (libstdc++ and libc++ give other values for the same
// engine), and every byte the project writes for a scene and seed must be the same on both.

#include <cmath>
#include <random>

namespace omnipitch {

/// Uniform in [0, 1): the top 53 bits of one draw, a double's whole mantissa.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Uniform in [lo, hi).
inline double uniformIn(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform01(rng);
}

/// Standard normal (mean 0, variance 1), by Box and Muller from two uniform draws; one
/// value per call, so that every call takes the same two draws.
inline double standardNormal(std::mt19937_64& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]: the logarithm is finite
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace omnipitch

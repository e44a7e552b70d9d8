#include "omnipitch/common/random.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <random>

using namespace omnipitch;

TEST_CASE("the engine is the standard's, the draws the project's own") {
  // The C++ standard fixes mt19937_64's sequence: its 10000th value from the default seed.
  std::mt19937_64 standard;
  standard.discard(9999);
  CHECK(standard() == 9981545732273789042ull);

  // The draws are the engine's integers through the project's arithmetic, so they are the
  // same bytes with any standard library: pinned here for seed 1.
  std::mt19937_64 rng(1);
  const std::uint64_t first = std::mt19937_64(1)();
  CHECK(uniform01(rng) == static_cast<double>(first >> 11) * 0x1.0p-53);
  // Pinned bit for bit: a change here changes every rendered carpet and sensor reading.
  CHECK(uniform01(rng) == 0x1.175c928118c7cp-3);
  std::mt19937_64 pinned(1);
  CHECK(standardNormal(pinned) == 0x1.676a93ccea5p-2);
  CHECK(standardNormal(pinned) == 0x1.16007c53e018dp+0);
  std::mt19937_64 a(1), b(1);
  for (int i = 0; i < 3; ++i) {
    const double u1 = 1.0 - uniform01(b), u2 = uniform01(b);
    CHECK(standardNormal(a) == std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2));
  }
}

TEST_CASE("uniform and normal draws have the moments they should") {
  std::mt19937_64 rng(20261216);
  constexpr int n = 200000;
  double su = 0, suu = 0, sn = 0, snn = 0, lo = 1, hi = 0, in_range = 0;
  for (int i = 0; i < n; ++i) {
    const double u = uniform01(rng);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    su += u;
    suu += u * u;
    const double x = standardNormal(rng);
    sn += x;
    snn += x * x;
    const double v = uniformIn(rng, -2.0, 3.0);
    in_range += v >= -2.0 && v < 3.0;
  }
  CHECK(lo >= 0.0);
  CHECK(hi < 1.0);
  CHECK(in_range == n);
  // Mean 1/2 and variance 1/12; mean 0 and variance 1: within 5 standard errors.
  CHECK(su / n == Approx(0.5).margin(5 * std::sqrt(1.0 / 12 / n)));
  CHECK(suu / n - (su / n) * (su / n) == Approx(1.0 / 12).margin(0.002));
  CHECK(sn / n == Approx(0.0).margin(5 / std::sqrt(n)));
  CHECK(snn / n == Approx(1.0).margin(5 * std::sqrt(2.0 / n)));
}

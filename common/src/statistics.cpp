#include "omnipitch/common/statistics.hpp"

#include <algorithm>
#include <cmath>

#include "omnipitch/common/error.hpp"

namespace omnipitch {

namespace {

// Where the q-quantile of n values lies: at k = q (n - 1), between order statistics lo and
// lo + 1 (checked: n > 0, q in [0, 1]).
struct Rank {
  double k;
  std::size_t lo;
};

Rank rankOf(std::size_t n, double q) {
  if (n == 0) throw InputError("quantile of an empty list");
  if (!(q >= 0 && q <= 1)) throw InputError("quantile: q must be in [0, 1]");
  const double k = q * static_cast<double>(n - 1);
  return {k, static_cast<std::size_t>(std::floor(k))};
}

double interpolate(const Rank& r, double low, double high) {
  return low + (r.k - static_cast<double>(r.lo)) * (high - low);
}

}  // namespace

double quantileOfSorted(const std::vector<double>& sorted, double q) {
  const Rank r = rankOf(sorted.size(), q);
  const std::size_t hi = std::min(r.lo + 1, sorted.size() - 1);
  return interpolate(r, sorted[r.lo], sorted[hi]);
}

double quantile(std::vector<double> values, double q) {
  const Rank r = rankOf(values.size(), q);
  // The two order statistics around k without sorting the rest (linear time; the
  // localizer takes the median of thousands of floor samples per frame).
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(r.lo);
  std::nth_element(values.begin(), at, values.end());
  const double low = *at;
  const double high = r.lo + 1 < values.size() ? *std::min_element(at + 1, values.end()) : low;
  return interpolate(r, low, high);
}

double medianOrZero(std::vector<double> values) {
  return values.empty() ? 0.0 : quantile(std::move(values), 0.5);
}

}  // namespace omnipitch

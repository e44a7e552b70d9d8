#include "omnipitch/common/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omnipitch {

double quantileOfSorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) throw std::invalid_argument("quantile of an empty list");
  if (!(q >= 0 && q <= 1)) throw std::invalid_argument("quantile: q must be in [0, 1]");
  const double k = q * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(k));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (k - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("quantile of an empty list");
  if (!(q >= 0 && q <= 1)) throw std::invalid_argument("quantile: q must be in [0, 1]");
  // The two order statistics around k without sorting the rest (linear time; the
  // localizer takes the median of thousands of floor samples per frame).
  const double k = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(k));
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(lo);
  std::nth_element(values.begin(), at, values.end());
  const double low = *at;
  const double high = lo + 1 < values.size() ? *std::min_element(at + 1, values.end()) : low;
  return low + (k - static_cast<double>(lo)) * (high - low);
}

double medianOrZero(std::vector<double> values) {
  return values.empty() ? 0.0 : quantile(std::move(values), 0.5);
}

}  // namespace omnipitch

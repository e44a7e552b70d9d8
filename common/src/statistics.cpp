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
  std::sort(values.begin(), values.end());
  return quantileOfSorted(values, q);
}

double medianOrZero(std::vector<double> values) {
  return values.empty() ? 0.0 : quantile(std::move(values), 0.5);
}

}  // namespace omnipitch

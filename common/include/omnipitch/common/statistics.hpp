#pragma once
// The one quantile of the project: every reported median, percentile and p95 is this one.
//
// Type 7 of Hyndman & Fan (R's default, NumPy's "linear"): with the n values sorted,
// x_(0) <= ... <= x_(n-1), the q-quantile is x_(k) at k = q (n - 1), linearly interpolated
// between the two order statistics around k.

#include <vector>

namespace omnipitch {

/// The q-quantile (q in [0, 1]) of `values`; throws InputError on an empty
/// list or q outside [0, 1].
double quantile(std::vector<double> values, double q);

/// The same on values already sorted ascending (no copy).
double quantileOfSorted(const std::vector<double>& sorted, double q);

/// quantile(values, 0.5); 0 for an empty list (a figure of no frames).
double medianOrZero(std::vector<double> values);

}  // namespace omnipitch

#pragma once
// Private: the sensor's Gaussian noise, fast and the same for a key whatever the threads.
//
// Value i of a frame's noise is a quantile of the normal distribution picked by 16 bits of
// SplitMix64's output for the frame's key (Steele, Lea and Flood 2014: a 64-bit counter
// through a fixed mix; it passes BigCrush). Each output gives four values. The quantile
// table holds the 2^16 midpoint quantiles of N(0, 1), so the values reach +-4.17 sigma and
// their variance is 0.9994 of the normal's. Compared with cv::RNG's fill (a serial
// generator), it needs no state between values, so any piece of a frame is filled
// alone (in parallel), and it
// costs a table look-up per value.

#include <cstddef>
#include <cstdint>

namespace omnipitch {

/// Adds N(0, sigma^2) to the `count` floats at `values`, drawn from `key`: they get values
/// `first` .. `first + count - 1` of the key's stream, so a frame's values, cut into any
/// pieces, get the same bytes as all at once.
void addGaussianNoise(float* values, std::size_t first, std::size_t count, double sigma,
                      std::uint64_t key);

}  // namespace omnipitch

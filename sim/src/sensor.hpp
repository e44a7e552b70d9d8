#pragma once
// Private: the sensor stage of the renderer (gain, blur, Gaussian noise), fast and the
// same bytes for a key whatever the threads.
//
// Noise: value i of a frame's noise is a quantile of the normal distribution picked by
// 16 bits of SplitMix64's output for the frame's key (Steele, Lea and Flood 2014: a 64-bit
// counter through a fixed mix; it passes BigCrush). Each output gives four values. The
// quantile table holds the 2^16 midpoint quantiles of N(0, 1), so the values reach
// +-4.17 sigma and their variance is 0.9994 of the normal's. Compared with cv::RNG's fill
// (a serial generator), it needs no state between values, so any piece of a frame is
// filled alone, and it costs a table look-up per value.

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>

#include "omnipitch/mirror/camera_model.hpp"
#include "omnipitch/sim/scene.hpp"

namespace omnipitch {

/// Adds N(0, sigma^2) to the `count` floats at `values`, drawn from `key`: they get values
/// `first` .. `first + count - 1` of the key's stream, so a frame's values, cut into any
/// pieces, get the same bytes as all at once.
void addGaussianNoise(float* values, std::size_t first, std::size_t count, double sigma,
                      std::uint64_t key);

/// The sensor's gain over a frame of `camera`: exposure x (1 - vignetting x min(1, r^2)) x
/// the over-exposure ramp towards the rim x the colour gain, r the distance from the image
/// of the mirror axis over the rim's radius; CV_32FC3 (BGR).
cv::Mat sensorGain(const SensorEffects& sensor, const CameraModel& camera);

/// Focus blur that grows towards the rim: each pixel blurred by a Gaussian of sigma
/// rim_sigma_px (r / rim_px)^2, r its distance from `center` (blends of five blurs).
void applyFocusBlur(const cv::Mat& bgr8, double rim_sigma_px, const Eigen::Vector2d& center,
                    double rim_px, cv::Mat* out);

struct SensorStage {
  cv::Mat gain;              // CV_32FC3, the image's size: exposure times vignetting
  double blur_sigma_px = 0;  // Gaussian blur (0: none)
  double noise_sigma = 0;    // Gaussian noise on [0, 1] values (0: none)
};

/// The sensor's view of an 8-bit BGR image: in floats on [0, 1], times the gain, blurred
/// (cv::GaussianBlur, its own kernel size for the sigma), plus the noise drawn from `key`,
/// back to 8 bits. The same bytes as those calls on the whole image, faster: OpenCV runs
/// convertTo, multiply and a float GaussianBlur on one thread, each over the whole image
/// (four passes through 9 MB at 1024 x 768); here each band of rows goes through all of
/// them at once, in the cache, on OpenCV's threads.
void applySensor(const cv::Mat& bgr8, const SensorStage& sensor, std::uint64_t key, cv::Mat* image);

}  // namespace omnipitch

#include "sensor.hpp"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "omnipitch/common/error.hpp"

namespace omnipitch {
namespace {

constexpr int kBits = 16;
constexpr std::size_t kQuantiles = std::size_t{1} << kBits;

// The inverse of the standard normal's CDF at (k + 0.5) / 2^16, by bisection on erfc (the
// lower half; the upper half is its mirror image). A plain function, not a lambda in the
// static's initializer: g++ tried to evaluate that lambda (implicitly constexpr) at
// compile time, 65 536 x 48 bisection steps, and spent 70 s before it gave up at erfc.
std::vector<float> makeQuantiles() {
  std::vector<float> t(kQuantiles);
  for (std::size_t k = 0; k < kQuantiles / 2; ++k) {
    const double p = (static_cast<double>(k) + 0.5) / kQuantiles;
    double lo = -6.0, hi = 0.0;  // Phi(lo) < p <= Phi(hi)
    for (int it = 0; it < 48; ++it) {
      const double mid = 0.5 * (lo + hi);
      (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
    }
    t[k] = static_cast<float>(0.5 * (lo + hi));
    t[kQuantiles - 1 - k] = -t[k];
  }
  return t;
}

const std::vector<float>& quantiles() {
  static const std::vector<float> table = makeQuantiles();
  return table;
}

constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ull;

std::uint64_t splitMix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

void addGaussianNoise(float* values, std::size_t first, std::size_t count, double sigma,
                      std::uint64_t key) {
  const std::vector<float>& q = quantiles();
  const std::uint64_t base = splitMix64(key);  // neighbouring keys: unrelated streams
  const auto scale = static_cast<float>(sigma);
  // Value i of the stream: bits 16 (i mod 4) of output i / 4.
  std::size_t i = first;
  const std::size_t end = first + count;
  while (i < end) {
    const std::size_t g = i / 4;
    const std::uint64_t z = splitMix64(base + (g + 1) * kGamma);
    const std::size_t group_end = std::min(end, 4 * g + 4);
    for (; i < group_end; ++i)
      values[i - first] += scale * q[(z >> (kBits * (i % 4))) & (kQuantiles - 1)];
  }
}

void applySensor(const cv::Mat& bgr8, const SensorStage& sensor, std::uint64_t key,
                 cv::Mat* image) {
  if (bgr8.type() != CV_8UC3 || sensor.gain.type() != CV_32FC3 || sensor.gain.size() != bgr8.size())
    throw InputError("applySensor: an 8-bit BGR image and a float gain of its size");
  constexpr int kBandRows = 32;
  const int rows = bgr8.rows;
  const bool blur = sensor.blur_sigma_px > 0;
  // cv::GaussianBlur's own kernel size for a float image and this sigma.
  const int kernel = blur ? (cvRound(sensor.blur_sigma_px * 4 * 2 + 1) | 1) : 1;
  const int reach = kernel / 2;
  const std::size_t row_values = static_cast<std::size_t>(bgr8.cols) * 3;
  image->create(bgr8.size(), CV_8UC3);
  const int bands = (rows + kBandRows - 1) / kBandRows;
  cv::parallel_for_(cv::Range(0, bands), [&](const cv::Range& range) {
    cv::Mat linear, blurred;
    for (int b = range.start; b < range.end; ++b) {
      // The band's rows and those the blur reaches around them, no more than the image
      // has: the blur of the band's rows reads them as the whole image's blur does, and
      // meets the image's own edges where it does.
      const int v0 = b * kBandRows, v1 = std::min(rows, v0 + kBandRows);
      const int h0 = std::max(0, v0 - reach), h1 = std::min(rows, v1 + reach);
      bgr8.rowRange(h0, h1).convertTo(linear, CV_32FC3, 1.0 / 255.0);
      cv::multiply(linear, sensor.gain.rowRange(h0, h1), linear);
      // Without a blur the band reaches no rows beyond its own: it takes the noise itself.
      cv::Mat sensed = linear.rowRange(v0 - h0, v1 - h0);
      if (blur) {
        cv::GaussianBlur(sensed, blurred, cv::Size(kernel, kernel), sensor.blur_sigma_px);
        sensed = blurred;
      }
      if (sensor.noise_sigma > 0) {
        addGaussianNoise(sensed.ptr<float>(), static_cast<std::size_t>(v0) * row_values,
                         static_cast<std::size_t>(v1 - v0) * row_values, sensor.noise_sigma, key);
      }
      cv::Mat out = image->rowRange(v0, v1);
      sensed.convertTo(out, CV_8UC3, 255.0);
    }
  });
}

void applyFocusBlur(const cv::Mat& bgr8, double rim_sigma_px, const Eigen::Vector2d& center,
                    double rim_px, cv::Mat* out) {
  if (!(rim_sigma_px > 0)) {
    bgr8.copyTo(*out);
    return;
  }
  // Blurs at sigma s k / kLevels, k = 0 .. kLevels, blended per pixel by its sigma,
  // s (r / rim)^2: linear between the two nearest levels.
  constexpr int kLevels = 4;
  std::vector<cv::Mat> levels(kLevels + 1);
  bgr8.convertTo(levels[0], CV_32FC3);
  for (int k = 1; k <= kLevels; ++k)
    cv::GaussianBlur(levels[0], levels[static_cast<std::size_t>(k)], cv::Size(),
                     rim_sigma_px * k / kLevels);
  cv::Mat blended(bgr8.size(), CV_32FC3);
  for (int v = 0; v < bgr8.rows; ++v) {
    cv::Vec3f* row = blended.ptr<cv::Vec3f>(v);
    for (int u = 0; u < bgr8.cols; ++u) {
      const double r = std::min(1.0, (Eigen::Vector2d(u, v) - center).norm() / rim_px);
      const double level = kLevels * r * r;
      const int k = std::min(kLevels - 1, static_cast<int>(level));
      const auto w = static_cast<float>(level - k);
      row[u] = (1.0f - w) * levels[static_cast<std::size_t>(k)].at<cv::Vec3f>(v, u) +
               w * levels[static_cast<std::size_t>(k + 1)].at<cv::Vec3f>(v, u);
    }
  }
  blended.convertTo(*out, CV_8UC3);
}

cv::Mat sensorGain(const SensorEffects& sensor, const CameraModel& camera) {
  const int width = camera.width(), height = camera.height();
  const double rim = camera.rimRadiusPx();
  cv::Mat gain(height, width, CV_32FC3);
  for (int v = 0; v < height; ++v) {
    cv::Vec3f* row = gain.ptr<cv::Vec3f>(v);
    for (int u = 0; u < width; ++u) {
      const double r2 = (Eigen::Vector2d(u, v) - camera.center()).squaredNorm() / (rim * rim);
      double g = sensor.exposure * (1.0 - sensor.vignetting * std::min(1.0, r2));
      // Over-exposure: from 1 at over_exposure_from of the rim up to its gain at the rim.
      const double from = sensor.over_exposure_from, r = std::min(1.0, std::sqrt(r2));
      if (r > from) g *= 1.0 + (sensor.over_exposure_gain - 1.0) * (r - from) / (1.0 - from);
      const Eigen::Vector3d& c = sensor.color_gain;  // r, g, b; the image is BGR
      row[u] = cv::Vec3f(static_cast<float>(g * c.z()), static_cast<float>(g * c.y()),
                         static_cast<float>(g * c.x()));
    }
  }
  return gain;
}

}  // namespace omnipitch

// The renderer's sensor stage (private, sim/src/sensor.hpp) against OpenCV's whole-image
// calls: it cuts the image into bands of rows to run them in the cache and on several
// threads, and must give their bytes.

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "omnipitch/common/error.hpp"
#include "sensor.hpp"

using omnipitch::addGaussianNoise;
using omnipitch::applySensor;
using omnipitch::SensorStage;

namespace {

// What the stage stands for: each step over the whole image, one after the other.
cv::Mat wholeImageSensor(const cv::Mat& bgr8, const SensorStage& s, std::uint64_t key) {
  cv::Mat f, out;
  bgr8.convertTo(f, CV_32FC3, 1.0 / 255.0);
  cv::multiply(f, s.gain, f);
  if (s.blur_sigma_px > 0) cv::GaussianBlur(f, f, cv::Size(0, 0), s.blur_sigma_px);
  if (s.noise_sigma > 0) addGaussianNoise(f.ptr<float>(), 0, f.total() * 3, s.noise_sigma, key);
  f.convertTo(out, CV_8UC3, 255.0);
  return out;
}

}  // namespace

TEST_CASE("the sensor stage in bands of rows gives the bytes of the whole-image calls") {
  cv::RNG rng(7);
  const int threads = cv::getNumThreads();
  // Sizes whose rows hold a number of values that is no multiple of the noise's groups of
  // four, and blurs that reach past a band of rows (sigma 12: 48 rows each way).
  for (const cv::Size size : {cv::Size(1024, 768), cv::Size(333, 257), cv::Size(21, 5)}) {
    cv::Mat bgr8(size, CV_8UC3), gain(size, CV_32FC3);
    rng.fill(bgr8, cv::RNG::UNIFORM, 0, 256);
    rng.fill(gain, cv::RNG::UNIFORM, 0.5, 1.2);
    for (const auto& [blur, noise] : std::vector<std::pair<double, double>>{
             {0.0, 0.0}, {0.5, 2.0 / 255}, {1.7, 0.0}, {3.3, 5.0 / 255}, {12.0, 2.0 / 255}}) {
      const SensorStage stage{gain, blur, noise};
      const std::uint64_t key = 1000003ull * 3 + 17;
      const cv::Mat expected = wholeImageSensor(bgr8, stage, key);
      for (const int n : {1, threads}) {
        CAPTURE(size.width, size.height, blur, noise, n);
        cv::setNumThreads(n);
        cv::Mat image;
        applySensor(bgr8, stage, key, &image);
        cv::setNumThreads(threads);
        REQUIRE(image.size() == size);
        REQUIRE(image.type() == CV_8UC3);
        CHECK(cv::norm(image, expected, cv::NORM_INF) == 0);
      }
    }
  }
}

TEST_CASE("the sensor stage refuses an image it cannot read") {
  const cv::Mat gain(4, 4, CV_32FC3, cv::Scalar::all(1.0));
  cv::Mat image;
  CHECK_THROWS_AS(applySensor(cv::Mat(4, 4, CV_8UC1), {gain, 0.5, 0.01}, 1, &image), InputError);
  CHECK_THROWS_AS(applySensor(cv::Mat(5, 4, CV_8UC3), {gain, 0.5, 0.01}, 1, &image), InputError);
}

TEST_CASE("sensor noise cut into pieces is the noise drawn at once") {
  constexpr std::size_t kN = 1001;
  std::vector<float> whole(kN, 0.0f), pieces(kN, 0.0f);
  addGaussianNoise(whole.data(), 0, kN, 0.01, 42);
  for (const auto& [first, last] : std::vector<std::pair<std::size_t, std::size_t>>{
           {0, 3}, {3, 10}, {10, 517}, {517, 518}, {518, kN}})
    addGaussianNoise(pieces.data() + first, first, last - first, 0.01, 42);
  CHECK(pieces == whole);
  // Another key: other values.
  std::vector<float> other(kN, 0.0f);
  addGaussianNoise(other.data(), 0, kN, 0.01, 43);
  CHECK(other != whole);
}

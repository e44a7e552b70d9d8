// The renderer's sensor stage (private, sim/src/sensor.hpp) against OpenCV's whole-image
// calls: it cuts the image into bands of rows to run them in the cache and on several
// threads, and must give their bytes.

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "omnipitch/common/error.hpp"
#include "omnipitch/mirror/profile_camera.hpp"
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

TEST_CASE("colour gain, over-exposure at the rim and focus blur towards it") {
  // A camera of 201 x 201 pixels, its axis at the middle, its rim 100 px out.
  omnipitch::ProfileCameraSpec spec;
  spec.profile.shape = "spherical";
  spec.profile.radius_m = 0.05;
  spec.rim_radius_m = 0.04;
  spec.vertex_height_m = 0.75;
  spec.vertex_distance_m = 0.1;
  spec.focal_px = 300;  // rim: 300 x 0.04 / 0.12 = 100 px
  spec.cx = spec.cy = 100;
  spec.width = spec.height = 201;
  const omnipitch::ProfileCamera camera(spec);
  REQUIRE(std::abs(camera.rimRadiusPx() - 100.0) < 1e-6);
  omnipitch::SensorEffects s;
  s.vignetting = 0;
  s.color_gain = {1.2, 1.0, 0.5};  // r, g, b
  s.over_exposure_gain = 3.0;
  s.over_exposure_from = 0.8;
  const cv::Mat gain = omnipitch::sensorGain(s, camera);
  const cv::Vec3f at_center = gain.at<cv::Vec3f>(100, 100), at_rim = gain.at<cv::Vec3f>(100, 200);
  const cv::Vec3f at_90 = gain.at<cv::Vec3f>(100, 190);  // 0.9 of the rim: half way up the ramp
  CHECK(at_center[0] == Approx(0.5));                    // BGR
  CHECK(at_center[1] == Approx(1.0));
  CHECK(at_center[2] == Approx(1.2));
  CHECK(at_rim[1] == Approx(3.0));
  CHECK(at_90[1] == Approx(2.0).epsilon(1e-6));
  // Mid grey saturates where the gain lifts it past white.
  SensorStage stage;
  stage.gain = gain;
  cv::Mat grey(201, 201, CV_8UC3, cv::Scalar(128, 128, 128)), out;
  applySensor(grey, stage, 1, &out);
  CHECK(out.at<cv::Vec3b>(100, 199)[1] == 255);
  CHECK(out.at<cv::Vec3b>(100, 100)[1] == 128);
  CHECK(out.at<cv::Vec3b>(100, 100)[0] == 64);

  // Focus blur: a checkerboard keeps its contrast at the axis and loses it near the rim.
  cv::Mat board(201, 201, CV_8UC3);
  for (int v = 0; v < 201; ++v)
    for (int u = 0; u < 201; ++u)
      board.at<cv::Vec3b>(v, u) =
          ((u / 2 + v / 2) % 2) ? cv::Vec3b(255, 255, 255) : cv::Vec3b(0, 0, 0);
  cv::Mat blurred;
  omnipitch::applyFocusBlur(board, 3.0, camera.center(), camera.rimRadiusPx(), &blurred);
  const auto contrast = [&](int u0, int v0) {
    cv::Mat patch = blurred(cv::Rect(u0, v0, 8, 8)), grey8;
    cv::cvtColor(patch, grey8, cv::COLOR_BGR2GRAY);
    double lo = 0, hi = 0;
    cv::minMaxLoc(grey8, &lo, &hi);
    return hi - lo;
  };
  CHECK(contrast(96, 96) >= 250);  // r < 6 px: sigma under 0.011 px
  CHECK(contrast(180, 96) <= 40);  // r about 0.85: sigma about 2.2 px over 2-px squares
}

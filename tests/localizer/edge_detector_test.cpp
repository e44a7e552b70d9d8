#include "omnipitch/localizer/edge_detector.hpp"

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace omnipitch;

namespace {
// A light ring on a darker floor: its two borders at known radii.
cv::Mat ringImage(double inner_r, double outer_r) {
  cv::Mat img(768, 1024, CV_8UC3, cv::Scalar(40, 110, 30));
  cv::circle(img, {512, 384}, static_cast<int>((inner_r + outer_r) / 2), cv::Scalar(230, 230, 230),
             static_cast<int>(outer_r - inner_r), cv::LINE_AA);
  return img;
}
}  // namespace

TEST_CASE("CPU Canny puts edges on the borders of a painted ring") {
  constexpr double kBorderPx = 1.5;  // Canny localizes a smoothed step within a pixel and a half
  const EdgeDetector detector(CannyOptions{}, cv::Mat());
  const EdgeImage e = detector.detect(ringImage(150, 160));
  CHECK(e.device == "cpu");
  int on = 0, near_border = 0;
  for (int v = 0; v < e.edges.rows; ++v) {
    for (int u = 0; u < e.edges.cols; ++u) {
      if (!e.edges.at<std::uint8_t>(v, u)) continue;
      ++on;
      const double r = std::hypot(u - 512.0, v - 384.0);
      if (std::abs(r - 150) <= kBorderPx || std::abs(r - 160) <= kBorderPx) ++near_border;
    }
  }
  // Two circles of ~950 and ~1000 edge pixels.
  CHECK(on > 1700);
  CHECK(near_border == on);
}

TEST_CASE("edges outside the search annulus are removed") {
  const EdgeDetector detector(CannyOptions{}, annulusMask({1024, 768}, {512, 384}, 50, 250));
  CHECK(cv::countNonZero(detector.detect(ringImage(290, 300)).edges) == 0);
  CHECK(cv::countNonZero(detector.detect(ringImage(150, 160)).edges) > 1700);
}

TEST_CASE("thresholds can come from the frame") {
  CannyOptions o;
  o.thresholds_from_image = true;
  const EdgeImage e = EdgeDetector(o, cv::Mat()).detect(ringImage(150, 160));
  CHECK(e.high_threshold >= 1.0);
  CHECK(e.low_threshold == Approx(o.low_factor * e.high_threshold));
  CHECK(cv::countNonZero(e.edges) > 1700);
}

TEST_CASE("bad Canny options and frames are errors that say what is wrong") {
  CannyOptions o;
  o.high_threshold = 10;
  REQUIRE_THROWS_WITH(EdgeDetector(o, cv::Mat()), Catch::Matchers::Contains("high_threshold"));
  REQUIRE_THROWS_WITH(parseCannyBackend("cuda"), Catch::Matchers::Contains("cpu or opencl"));
  const EdgeDetector d(CannyOptions{}, annulusMask({640, 480}, {320, 240}, 10, 200));
  REQUIRE_THROWS_WITH(d.detect(ringImage(10, 20)), Catch::Matchers::Contains("1024x768") &&
                                                       Catch::Matchers::Contains("640x480"));
}

#include "omnipitch/localizer/search_mask.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "omnipitch/common/error.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

TEST_CASE("a static mask leaves out what is dark in every frame and outside the mirror") {
  cv::Mat a(100, 100, CV_8UC3, cv::Scalar(120, 120, 120)), b = a.clone();
  cv::rectangle(a, {40, 0}, {45, 99}, cv::Scalar(5, 5, 5), cv::FILLED);  // a strut in both
  cv::rectangle(b, {40, 0}, {45, 99}, cv::Scalar(5, 5, 5), cv::FILLED);
  cv::rectangle(b, {70, 70}, {75, 75}, cv::Scalar(0, 0, 0), cv::FILLED);  // a passing shadow
  const cv::Mat m = staticMask({a, b}, {50, 50}, 45, 50, 1).mask;
  CHECK(m.at<std::uint8_t>(50, 42) == 0);    // the strut
  CHECK(m.at<std::uint8_t>(50, 39) == 0);    // grown by a pixel
  CHECK(m.at<std::uint8_t>(72, 72) == 255);  // dark in one frame only: searched
  CHECK(m.at<std::uint8_t>(50, 60) == 255);
  CHECK(m.at<std::uint8_t>(2, 2) == 0);  // outside the mirror
}

TEST_CASE("with three frames or more a static mask also leaves out the edges seen in all") {
  // A mid-grey strut on a bright floor (not dark: the dark rule keeps it) in every frame,
  // and a white line that moves from frame to frame, as the field's lines do.
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 3; ++k) {
    cv::Mat f(120, 120, CV_8UC3, cv::Scalar(150, 150, 150));
    cv::rectangle(f, {30, 10}, {37, 110}, cv::Scalar(90, 90, 90), cv::FILLED);
    cv::rectangle(f, {60 + 15 * k, 10}, {64 + 15 * k, 110}, cv::Scalar(250, 250, 250), cv::FILLED);
    frames.push_back(f);
  }
  const StaticMask m = staticMask(frames, {60, 60}, 100, 50, 0);
  REQUIRE(m.edges_used);
  CHECK(m.dark_px == 0);
  CHECK(m.edge_px > 2 * 80);  // both long sides of the strut, at least
  const auto searched = [&](const StaticMask& s, int col) {
    return s.mask.at<std::uint8_t>(60, col) == 255;
  };
  CHECK_FALSE(searched(m, 30));  // the strut's left border
  CHECK_FALSE(searched(m, 37));  // and its right one
  CHECK(searched(m, 34));        // its flat middle has no edge to hide
  for (const int col : {60, 64, 75, 79, 90, 94}) CHECK(searched(m, col));  // the moving line
  CHECK(searched(m, 50));

  // Two frames are too few to tell a static edge from a line that stayed put.
  const StaticMask two = staticMask({frames[0], frames[1]}, {60, 60}, 100, 50, 0);
  CHECK_FALSE(two.edges_used);
  CHECK(searched(two, 30));
  CHECK(searched(staticMask(frames, {60, 60}, 100, 50, 0, false), 30));
}

TEST_CASE("a calibration that carries its mask is searched from its smallest radius") {
  // The lab's carpet calibration, its smallest radius moved in to 20 px, with a mask that
  // leaves out nothing: the body is the mask's to hide, not a share of the rim's.
  const std::filesystem::path dir = test::scratchDir("calibration_mask");
  nlohmann::json j = nlohmann::json::parse(
      std::ifstream(test::sourcePath("scenes/real/cnc-lab-2015/calib-carpet.json")));
  j["min_radius_px"] = 20.0;
  cv::imwrite((dir / "all.png").string(), cv::Mat(480, 640, CV_8U, cv::Scalar(255)));
  j["mask"] = "all.png";
  const std::string source = (dir / "calib.json").string();  // the mask's folder
  const RadialCalibration with_mask = RadialCalibration::fromJson(j, source);
  REQUIRE(with_mask.maskPath() == (dir / "all.png").string());
  j.erase("mask");
  const RadialCalibration without = RadialCalibration::fromJson(j, source);
  const Eigen::Vector2d c = with_mask.center();
  // 30 px from the center: inside the default body (0.7 m; the polynomial, fitted to the
  // carpet's rings from 97 px out, is below 0 m there).
  const int u = static_cast<int>(std::lround(c.x() + 30)), v = static_cast<int>(std::lround(c.y()));
  CHECK(calibrationSearchMask(with_mask, {640, 480}, 0, std::nullopt, "").at<std::uint8_t>(v, u) ==
        255);
  CHECK(calibrationSearchMask(without, {640, 480}, 0, std::nullopt, "").at<std::uint8_t>(v, u) ==
        0);
  // 15 px: inside the calibration's smallest radius, never searched.
  const int u15 = static_cast<int>(std::lround(c.x() + 15));
  CHECK(
      calibrationSearchMask(with_mask, {640, 480}, 0, std::nullopt, "").at<std::uint8_t>(v, u15) ==
      0);
}

TEST_CASE("the robot's own body is a floor distance, whatever the mirror") {
  // The floor out to 0.7 m (kDefaultBodyRadiusM) is not searched under either shipped
  // mirror; a quarter of the rim's radius, the rule before, hid 0.70 m under one and
  // 0.44 m under the other.
  for (const char* mirror : {"scenes/mirrors/default.json", "scenes/mirrors/narrow_lens.json"}) {
    CAPTURE(mirror);
    const OmniCamera camera(loadMirrorSpec(test::sourcePath(mirror)));
    const RadialCalibration calibration = calibrateCamera(camera).calibration;
    const cv::Size size(camera.spec().width, camera.spec().height);
    const auto searched = [&](const cv::Mat& mask, double distance_m) {
      const Eigen::Vector2d px = *calibration.floorToPixel({distance_m, 0.0});
      return mask.at<std::uint8_t>(static_cast<int>(std::lround(px.y())),
                                   static_cast<int>(std::lround(px.x()))) != 0;
    };
    const cv::Mat by_default =
        calibrationSearchMask(calibration, size, camera.rimRadiusPx(), std::nullopt, "");
    CHECK_FALSE(searched(by_default, 0.66));
    CHECK(searched(by_default, 0.74));
    const cv::Mat small = calibrationSearchMask(calibration, size, camera.rimRadiusPx(), 0.4, "");
    CHECK_FALSE(searched(small, 0.36));
    CHECK(searched(small, 0.44));
    CHECK(searched(small, 0.66));
    CHECK_THROWS_WITH(searchMask(calibration, size, camera.rimRadiusPx(), 80.0),
                      Catch::Contains("body radius 80 m") && Catch::Contains("reach"));
    CHECK_THROWS_AS(searchMask(calibration, size, camera.rimRadiusPx(), -0.1), InputError);
  }
}

// The mirror's image found in frames alone (calib/mirror_image.hpp): on drawn frames whose
// circle is known, on the lab's recorded frames against the center their carpet's rings
// are concentric about, and the frames it must refuse.

#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <string>
#include <vector>

#include "omnipitch/calib/mirror_image.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

// A 640 x 480 frame: inside a circle about `center` of `radius`, blobs placed by `seed`
// (the field seen from another pose each frame); outside it a static grey holder ring and
// a dark surround; a static black body and three struts inside, as a real robot's.
cv::Mat drawnFrame(const cv::Point2d& center, double radius, unsigned seed) {
  constexpr int kShift = 8;  // sub-pixel circles for cv::circle
  const auto fixed = [](const cv::Point2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x * (1 << kShift))),
                     static_cast<int>(std::lround(p.y * (1 << kShift))));
  };
  const auto scaled = [](double r) { return static_cast<int>(std::lround(r * (1 << kShift))); };
  cv::Mat f(480, 640, CV_8UC3, cv::Scalar(12, 12, 12));
  cv::circle(f, fixed(center), scaled(radius + 40), cv::Scalar(120, 120, 120), cv::FILLED,
             cv::LINE_AA, kShift);
  // Texture that differs everywhere from frame to frame, as the field and the hall do
  // seen from another pose.
  cv::Mat noise(120, 160, CV_8UC3), scene;
  cv::RNG(seed).fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::resize(noise, scene, {640, 480}, 0, 0, cv::INTER_NEAREST);
  cv::Mat disc(480, 640, CV_8U, cv::Scalar(0));
  cv::circle(disc, fixed(center), scaled(radius), cv::Scalar(255), cv::FILLED, cv::LINE_8, kShift);
  scene.copyTo(f, disc);
  cv::circle(f, center, 45, cv::Scalar(5, 5, 5), cv::FILLED);
  for (const double a : {0.3, 2.4, 4.5}) {
    const cv::Point2d end = center + radius * cv::Point2d(std::cos(a), std::sin(a));
    cv::line(f, center, end, cv::Scalar(5, 5, 5), 7);
  }
  return f;
}

}  // namespace

TEST_CASE("the mirror's image: a drawn circle's center and radius come back") {
  const cv::Point2d center(331.4, 228.7);
  constexpr double kRadius = 196.3;
  std::vector<cv::Mat> frames;
  for (unsigned k = 0; k < 4; ++k) frames.push_back(drawnFrame(center, kRadius, 10 + k));
  const MirrorImage m = findMirrorImage(frames);
  INFO("center " << m.center_px.transpose() << ", radius " << m.rim_radius_px << ", "
                 << m.rays_on_rim << " rays on the rim, rms " << m.rms_px);
  // The drawn disc's edge pixels are whole pixels: half a pixel of rounding at most.
  constexpr double kDrawnPx = 0.5;
  CHECK((m.center_px - Eigen::Vector2d(center.x, center.y)).norm() < kDrawnPx);
  CHECK(std::abs(m.rim_radius_px - kRadius) < 2 * kDrawnPx);
  // The three struts' rays (7 px wide at up to 196 px: 1 degree each) are the ones off.
  CHECK(m.rays_on_rim >= m.rays - 30);
}

TEST_CASE("the mirror's image: the lab's frames, the same circle from any three of them") {
  const std::string dir = test::sourcePath("data/real/cnc-lab-2015/");
  std::vector<cv::Mat> all;
  for (const char* name :
       {"log-image-0001.png", "log-image-0002.png", "log-image-0003.png", "log-image-0004.png"})
    all.push_back(cv::imread(dir + name, cv::IMREAD_COLOR));
  const MirrorImage m = findMirrorImage(all);
  // calib fit --carpet --fit-center: the point the carpet's rings are concentric about,
  // the mirror's axis; the rim's center may lie beside it by the mounting.
  const RadialCalibration carpet =
      RadialCalibration::load(test::sourcePath("scenes/real/cnc-lab-2015/calib-carpet.json"));
  INFO("four frames: center " << m.center_px.transpose() << " (the carpet's axis "
                              << carpet.center().transpose() << "), radius " << m.rim_radius_px
                              << ", " << m.rays_on_rim << " of " << m.rays
                              << " rays on the rim, rms " << m.rms_px);
  // The rim lies beyond the carpet's outermost ring (4 m), and the circle holds the axis.
  CHECK(m.rim_radius_px > carpet.maxRadiusPx());
  CHECK((m.center_px - carpet.center()).norm() < 0.1 * m.rim_radius_px);
  // Any three of the four frames find the same circle: what the frames show, not which.
  constexpr double kRepeatPx = 1.5;
  for (std::size_t left_out = 0; left_out < all.size(); ++left_out) {
    std::vector<cv::Mat> three;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (i != left_out) three.push_back(all[i]);
    const MirrorImage t = findMirrorImage(three);
    INFO("without frame " << left_out + 1 << ": center " << t.center_px.transpose() << ", radius "
                          << t.rim_radius_px);
    CHECK((t.center_px - m.center_px).norm() < kRepeatPx);
    CHECK(std::abs(t.rim_radius_px - m.rim_radius_px) < kRepeatPx);
  }
}

TEST_CASE("the mirror's image: one frame, frames that do not differ, mixed sizes are refused") {
  const cv::Mat f = drawnFrame({320, 240}, 200, 1);
  CHECK_THROWS_AS(findMirrorImage({f}), InputError);
  CHECK_THROWS_WITH(findMirrorImage({f}), Catch::Contains("two frames"));
  CHECK_THROWS_WITH(findMirrorImage({f, f.clone()}), Catch::Contains("nothing moves"));
  CHECK_THROWS_WITH(findMirrorImage({f, cv::Mat(100, 100, CV_8UC3)}), Catch::Contains("frame 1"));
  MirrorImageOptions bad;
  bad.rays = 3;
  CHECK_THROWS_WITH(findMirrorImage({f, drawnFrame({320, 240}, 200, 2)}, bad),
                    Catch::Contains("rays"));
}

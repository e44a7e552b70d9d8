// The localizer on real recorded frames (data/real/cnc-lab-2015: four 640x480 frames
// of a lab field, no ground truth): judged by the model fit at the pose it finds.

#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>

#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/localizer/search_mask.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

TEST_CASE("real lab frames: a pose whose segment points lie on the field's lines") {
  // Canny finds both borders of a line, 6 cm from its centerline on a 12.2 cm line: even
  // rendered frames at poses within 2 cm of the truth give fit medians of 7-9 cm. 10 cm is
  // the bar the issue sets.
  constexpr double kMaxFitMedianM = 0.10;
  const std::string real = test::sourcePath("data/real/cnc-lab-2015/");
  const std::string ours = test::sourcePath("scenes/real/cnc-lab-2015/");
  const FieldSpec field = loadFieldSpec(ours + "field.json");
  // The carpet's rings (the bar) and the team's distance table; each carries the
  // mask of the robot's body and the struts.
  for (const char* calib : {"calib-carpet.json", "calib-table.json"}) {
    const RadialCalibration calibration = RadialCalibration::load(ours + calib);
    REQUIRE(!calibration.maskPath().empty());
    const Localizer localizer(Rectifier::fromCalibration(calibration), field,
                              calibrationSearchMask(calibration, {640, 480}, 0, 0, ""));
    std::printf("with %s:\n", calib);
    for (const char* name :
         {"log-image-0001.png", "log-image-0002.png", "log-image-0003.png", "log-image-0004.png"}) {
      const cv::Mat frame = cv::imread(real + name, cv::IMREAD_COLOR);
      REQUIRE(!frame.empty());
      const Localization r = localizer.localize(frame);
      std::printf(
          "%s: %s pose (%.2f, %.2f, %.1f deg), fit median %.3f m, p90 %.3f m, %.0f %% "
          "within 15 cm, %d of %d points on the field\n",
          name, r.estimate.ok ? "" : "NO", r.estimate.field_from_robot.x(),
          r.estimate.field_from_robot.y(), r.estimate.field_from_robot.theta * 180 / M_PI,
          r.fit.median_distance_m, r.fit.p90_distance_m, 100 * r.fit.within_15cm, r.fit.on_field,
          r.fit.points);
      INFO(name << ": " << poseFailureText(r.estimate.failure));
      CHECK(r.estimate.ok);
      CHECK(r.fit.median_distance_m <= kMaxFitMedianM);
    }
  }
}

TEST_CASE("real lab frames in dim, uneven light: thresholds from the image keep the pose") {
  // Each frame under a light 0.3 times as bright at its right edge, falling to a tenth at
  // its left (a gain from 0.105 to 0.3, straight across). Fixed thresholds (40, 100 grey
  // levels) lose the lines ("too few segments"); thresholds from the frame's median
  // gradient must give the pose found in full light, or its twin, within 10 cm and 2 deg.
  constexpr double kAgreeM = 0.10, kAgreeDeg = 2.0;
  const std::string real = test::sourcePath("data/real/cnc-lab-2015/");
  const std::string ours = test::sourcePath("scenes/real/cnc-lab-2015/");
  const FieldSpec field = loadFieldSpec(ours + "field.json");
  const RadialCalibration calibration = RadialCalibration::load(ours + "calib-carpet.json");
  const cv::Mat mask = calibrationSearchMask(calibration, {640, 480}, 0, 0, "");
  const Localizer full_light(Rectifier::fromCalibration(calibration), field, mask);
  LocalizerOptions options;
  options.canny.thresholds_from_image = true;
  const Localizer adaptive(Rectifier::fromCalibration(calibration), field, mask, options);
  const Localizer fixed(Rectifier::fromCalibration(calibration), field, mask);
  for (const char* name :
       {"log-image-0001.png", "log-image-0002.png", "log-image-0003.png", "log-image-0004.png"}) {
    const cv::Mat frame = cv::imread(real + name, cv::IMREAD_COLOR);
    REQUIRE(!frame.empty());
    cv::Mat gain(frame.size(), CV_32FC3), lit;
    for (int x = 0; x < frame.cols; ++x) {
      const float g = static_cast<float>(0.3 * (0.35 + 0.65 * x / (frame.cols - 1.0)));
      gain.col(x).setTo(cv::Scalar(g, g, g));
    }
    frame.convertTo(lit, CV_32FC3);
    lit = lit.mul(gain);
    lit.convertTo(lit, CV_8UC3);
    const PoseEstimate reference = full_light.localize(frame).estimate;
    const Localization dim = adaptive.localize(lit);
    const Localization dim_fixed = fixed.localize(lit);
    std::printf(
        "%s in dim light: %s (%.2f, %.2f, %.1f deg), fit median %.3f m; fixed thresholds: %s\n",
        name, dim.estimate.ok ? "pose" : "NO pose", dim.estimate.field_from_robot.x(),
        dim.estimate.field_from_robot.y(), dim.estimate.field_from_robot.theta * 180 / M_PI,
        dim.fit.median_distance_m,
        dim_fixed.estimate.ok ? "pose" : poseFailureText(dim_fixed.estimate.failure));
    REQUIRE(reference.ok);
    INFO(name << ": " << poseFailureText(dim.estimate.failure));
    REQUIRE(dim.estimate.ok);
    // The same pose or its twin (the center-line symmetry is open).
    const Pose2& p = dim.estimate.field_from_robot;
    bool agrees = false;
    for (const Pose2& q : {reference.field_from_robot, reference.twin}) {
      agrees = agrees || ((p.t - q.t).norm() < kAgreeM &&
                          std::abs(wrapAngle(p.theta - q.theta)) * 180 / M_PI < kAgreeDeg);
    }
    CHECK(agrees);
  }
}

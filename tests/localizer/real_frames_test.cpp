// The localizer on real recorded frames (data/real/cnc-lab-2015: four 640x480 frames
// of a lab field, no ground truth): judged by the model fit at the pose it finds.

#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <utility>

#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/localizer/localizer_setup.hpp"
#include "omnipitch/localizer/search_mask.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

TEST_CASE("real lab frames: a pose whose segment points lie on the field's lines") {
  // Canny finds both borders of a line, 6 cm from its centerline on a 12.2 cm line: even
  // rendered frames at poses within 2 cm of the truth give fit medians of 7-9 cm. 10 cm is
  // the bar the issue sets.
  constexpr double kMaxFitMedianM = 0.10;
  // The team's distance table and the carpet's rings differ by 8-10 cm at 3.8-4 m (`calib
  // compare`), and the lab's outer lines are seen there: with the table some land on the
  // run-off. The pose is right either way (within 10 cm of the carpet's); where the table's
  // is refused, it is for those lines (log-image-0002, confidence 0.74).
  constexpr double kAgreeM = 0.10, kAgreeDeg = 2.0;
  const std::string real = test::sourcePath("data/real/cnc-lab-2015/");
  const std::string ours = test::sourcePath("scenes/real/cnc-lab-2015/");
  const FieldSpec field = loadFieldSpec(ours + "field.json");
  const auto localizerWith = [&](const char* calib) {
    const RadialCalibration calibration = RadialCalibration::load(ours + calib);
    REQUIRE(!calibration.maskPath().empty());  // the robot's body and the struts
    LocalizerSetup setup;
    setup.image_size = {640, 480};
    return makeLocalizer(calibration, field, setup);
  };
  const Localizer carpet = localizerWith("calib-carpet.json");
  const Localizer table = localizerWith("calib-table.json");
  for (const char* name :
       {"log-image-0001.png", "log-image-0002.png", "log-image-0003.png", "log-image-0004.png"}) {
    const cv::Mat frame = cv::imread(real + name, cv::IMREAD_COLOR);
    REQUIRE(!frame.empty());
    const Localization r = carpet.localize(frame);
    const Localization t = table.localize(frame);
    for (const auto& [calib, l] : {std::pair{"carpet", &r}, std::pair{"table", &t}}) {
      std::printf(
          "%s with the %s calibration: %s pose (%.2f, %.2f, %.1f deg), confidence %.3f, fit "
          "median %.3f m, p90 %.3f m, %.0f %% within 15 cm, %d of %d points on the field, line "
          "support %.2f\n",
          name, calib, l->estimate.ok ? "a" : poseFailureText(l->estimate.failure),
          l->fit.field_from_robot.x(), l->fit.field_from_robot.y(),
          l->fit.field_from_robot.theta * 180 / M_PI, l->estimate.confidence,
          l->fit.median_distance_m, l->fit.p90_distance_m, 100 * l->fit.within_15cm,
          l->fit.on_field, l->fit.points, l->support.share);
    }
    INFO(name << ": " << poseFailureText(r.estimate.failure));
    CHECK(r.estimate.ok);
    CHECK(r.fit.median_distance_m <= kMaxFitMedianM);
    CHECK((t.estimate.ok || t.estimate.failure == PoseFailure::kLinesBeyondField));
    CHECK(t.fit.median_distance_m <= kMaxFitMedianM);
    bool agrees = false;
    for (const Pose2& q : {r.estimate.field_from_robot, r.estimate.twin}) {
      const Pose2& p = t.fit.field_from_robot;
      agrees = agrees || ((p.t - q.t).norm() < kAgreeM &&
                          std::abs(wrapAngle(p.theta - q.theta)) * 180 / M_PI < kAgreeDeg);
    }
    CHECK(agrees);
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
  LocalizerSetup setup;
  setup.image_size = {640, 480};
  const Localizer full_light = makeLocalizer(calibration, field, setup);
  const Localizer fixed = makeLocalizer(calibration, field, setup);
  setup.options.canny.thresholds_from_image = true;
  const Localizer adaptive = makeLocalizer(calibration, field, setup);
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
        "%s in dim light: %s (%.2f, %.2f, %.1f deg), confidence %.3f (field %.3f), fit median %.3f "
        "m; fixed thresholds: %s\n",
        name, dim.estimate.ok ? "pose" : "NO pose", dim.estimate.field_from_robot.x(),
        dim.estimate.field_from_robot.y(), dim.estimate.field_from_robot.theta * 180 / M_PI,
        dim.estimate.confidence, dim.fit.on_field_inlier_fraction, dim.fit.median_distance_m,
        dim_fixed.estimate.ok ? "pose" : poseFailureText(dim_fixed.estimate.failure));
    REQUIRE(reference.ok);
    INFO(name << ": " << poseFailureText(dim.estimate.failure));
    CHECK(dim.estimate.ok);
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

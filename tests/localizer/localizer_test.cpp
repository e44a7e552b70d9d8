// The Localizer as a whole, without the renderer: frames drawn with OpenCV, each field line
// a 12.5 cm strip painted through the calibration's own floor-to-pixel map, so the pose
// behind every frame is known exactly. (The renderer's frames are tests/e2e/'s.)

#include "omnipitch/localizer/localizer.hpp"

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "omnipitch/common/error.hpp"
#include "omnipitch/field/field_polylines.hpp"
#include "omnipitch/localizer/localizer_setup.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

struct DrawnBench {
  FieldSpec field = loadFieldSpec(test::sourcePath("scenes/fields/msl2023.json"));
  OmniCamera camera{loadMirrorSpec(test::sourcePath("scenes/mirrors/default.json"))};
  RadialCalibration calibration = calibrateCamera(camera).calibration;
  cv::Size size{camera.spec().width, camera.spec().height};
  LocalizerSetup setup() const {
    LocalizerSetup s;
    s.image_size = size;
    s.rim_px = camera.rimRadiusPx();
    return s;
  }
};

const DrawnBench& drawnBench() {
  static const DrawnBench b;
  return b;
}

// A green carpet with the field's lines in white as a robot at `field_from_robot` sees
// them: every 2 cm piece of a line's centerline, widened to the paint's width, through
// calibration.floorToPixel (pieces beyond the calibration's reach are left out).
cv::Mat drawnFrame(const Pose2& field_from_robot) {
  const DrawnBench& b = drawnBench();
  cv::Mat image(b.size, CV_8UC3, cv::Scalar(40, 120, 50));
  const Pose2 robot_from_field = field_from_robot.inverse();
  const double half_width = b.field.line_width_m / 2;
  for (const std::vector<Eigen::Vector2d>& line : fieldPolylines(FieldModel(b.field), 0.02)) {
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      const Eigen::Vector2d a = robot_from_field * line[i], c = robot_from_field * line[i + 1];
      const Eigen::Vector2d along = (c - a).normalized();
      const Eigen::Vector2d across(-along.y(), along.x());
      std::vector<cv::Point> corners;
      const std::array<Eigen::Vector2d, 4> strip = {
          a + half_width * across, c + half_width * across, c - half_width * across,
          a - half_width * across};
      for (const Eigen::Vector2d& p : strip) {
        const std::optional<Eigen::Vector2d> px = b.calibration.floorToPixel(p);
        if (!px) break;
        corners.emplace_back(static_cast<int>(std::lround(px->x())),
                             static_cast<int>(std::lround(px->y())));
      }
      if (corners.size() == 4) cv::fillConvexPoly(image, corners, cv::Scalar(235, 235, 235));
    }
  }
  return image;
}

}  // namespace

TEST_CASE("the localizer finds the pose behind frames drawn through its calibration") {
  // Drawn lines have no blur, noise or occluders; what is left is the pixel grid (the
  // strips' corners rounded to whole pixels) and the stages' own tolerances. The rendered
  // frames of tests/e2e/ are held to 10 cm and 2 degrees.
  constexpr double kPositionM = 0.05, kHeadingDeg = 1.0;
  const Pose2 truth = GENERATE(Pose2(0.4, -0.3, 0.2), Pose2(-2.0, 1.5, 2.5), Pose2(3.5, 2.0, -1.1));
  INFO("truth " << truth.x() << ", " << truth.y() << ", " << truth.theta);
  const Localizer localizer =
      makeLocalizer(drawnBench().calibration, drawnBench().field, drawnBench().setup());
  const cv::Mat frame = drawnFrame(truth);
  const Localization r = localizer.localize(frame);
  INFO("failure: " << poseFailureText(r.estimate.failure));
  REQUIRE(r.estimate.ok);
  const auto error = [&](const Pose2& p) {
    return std::make_pair((p.t - truth.t).norm(),
                          std::abs(wrapAngle(p.theta - truth.theta)) * kDegPerRad);
  };
  const auto right = error(r.estimate.field_from_robot), twin = error(r.estimate.twin);
  const auto folded = right.first < twin.first ? right : twin;
  CHECK(folded.first < kPositionM);
  CHECK(folded.second < kHeadingDeg);
  CHECK(r.estimate.confidence > 0.5);

  // localize() is observe() then solve(): the same pose to the bit.
  Localization split = localizer.observe(frame);
  CHECK_FALSE(split.estimate.ok);  // nothing solved yet
  localizer.solve(&split);
  REQUIRE(split.estimate.ok);
  CHECK(split.estimate.field_from_robot.t == r.estimate.field_from_robot.t);
  CHECK(split.estimate.field_from_robot.theta == r.estimate.field_from_robot.theta);

  // One grid shared by two localizers of the field: the pose of its own grid, to the bit.
  const auto grid = std::make_shared<const NearestLineGrid>(FieldModel(drawnBench().field));
  const Localizer first = makeLocalizer(drawnBench().calibration, grid, drawnBench().setup());
  const Localizer second = makeLocalizer(drawnBench().calibration, grid, drawnBench().setup());
  CHECK(&first.grid() == &second.grid());
  const Localization shared = second.localize(frame);
  REQUIRE(shared.estimate.ok);
  CHECK(shared.estimate.field_from_robot.t == r.estimate.field_from_robot.t);
  CHECK(shared.estimate.field_from_robot.theta == r.estimate.field_from_robot.theta);
  CHECK(shared.estimate.confidence == r.estimate.confidence);
}

TEST_CASE(
    "a frame with no lines has no pose and says why, and a frame of another size is refused") {
  const Localizer localizer =
      makeLocalizer(drawnBench().calibration, drawnBench().field, drawnBench().setup());
  const cv::Mat carpet(drawnBench().size, CV_8UC3, cv::Scalar(40, 120, 50));
  const Localization r = localizer.localize(carpet);
  CHECK_FALSE(r.estimate.ok);
  CHECK(r.estimate.failure == PoseFailure::kTooFewSegments);
  CHECK(r.hypotheses.empty());
  const cv::Mat small(drawnBench().size / 2, CV_8UC3, cv::Scalar(40, 120, 50));
  CHECK_THROWS_AS(localizer.localize(small), InputError);
}

TEST_CASE("the localizer's options are checked when it is made") {
  LocalizerSetup setup = drawnBench().setup();
  setup.options.min_inlier_fraction = 2.0;
  CHECK_THROWS_AS(makeLocalizer(drawnBench().calibration, drawnBench().field, setup), InputError);
  setup = drawnBench().setup();
  setup.mask_path = "/no/such/mask.png";
  CHECK_THROWS_WITH(makeLocalizer(drawnBench().calibration, drawnBench().field, setup),
                    Catch::Matchers::Contains("/no/such/mask.png"));
  CHECK_THROWS_WITH(makeLocalizer(drawnBench().calibration, nullptr, drawnBench().setup()),
                    Catch::Matchers::Contains("no field grid"));
}

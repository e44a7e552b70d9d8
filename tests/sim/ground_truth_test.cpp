// The renderer's ground truth and its scene objects, without a GL context: the line mask
// and the circle's visibility from sample ids painted here, the objects of a scene file
// against what the file says, the sensor's gain against its formula.

#include "ground_truth.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "omnipitch/sim/mesh.hpp"
#include "scene_objects.hpp"
#include "sensor.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

const Scene& truthScene() {
  static const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  return scene;
}

// Sample ids where the circle's centerline is painted with `id` over the arc [from, to)
// (radians, field frame) as the camera at `pose` sees it, `ss` samples a pixel.
cv::Mat paintedCircle(const OmniCamera& camera, const Pose2& pose, int ss, double from, double to,
                      std::uint16_t id) {
  cv::Mat ids(camera.spec().height * ss, camera.spec().width * ss, CV_16U, cv::Scalar(0));
  const double r = truthScene().field.center_circle_radius_m;
  for (int k = 0; k < 20000; ++k) {
    const double phi = from + (to - from) * (k + 0.5) / 20000;
    const auto px =
        camera.floorToPixel(pose.inverse() * Eigen::Vector2d(r * std::cos(phi), r * std::sin(phi)));
    if (!px) continue;
    const int u = static_cast<int>(std::lround(px->x())),
              v = static_cast<int>(std::lround(px->y()));
    if (u < 0 || v < 0 || u >= camera.spec().width || v >= camera.spec().height) continue;
    ids.at<std::uint16_t>(v * ss + ss - 1, u * ss) = id;  // one sample of the pixel
  }
  return ids;
}

}  // namespace

TEST_CASE("a pixel is in the line mask when any of its samples shows a line") {
  const int ss = 2;
  cv::Mat ids(8 * ss, 10 * ss, CV_16U, cv::Scalar(surface_id::kCarpet));
  ids.at<std::uint16_t>(3, 5) = surface_id::kFirstLine;        // pixel (2, 1)
  ids.at<std::uint16_t>(10, 19) = surface_id::kFirstLine + 4;  // pixel (9, 5)
  ids.at<std::uint16_t>(0, 0) = surface_id::kFirstLine + 5;    // not a line of this field
  const cv::Mat mask = lineMask(ids, ss, surface_id::kFirstLine, surface_id::kFirstLine + 5);
  REQUIRE(mask.size() == cv::Size(10, 8));
  CHECK(cv::countNonZero(mask) == 2);
  CHECK(mask.at<std::uint8_t>(1, 2) == 255);
  CHECK(mask.at<std::uint8_t>(5, 9) == 255);
}

TEST_CASE("the circle's visibility is the share of its centerline whose pixels show paint") {
  const OmniCamera camera(truthScene().mirror);
  const Pose2 pose(-1.5, 0.8, 0.3);
  const std::uint16_t circle = surface_id::kFirstLine + 3, halfway = surface_id::kFirstLine + 2;
  const std::uint16_t end_line = surface_id::kFirstLine + 20;
  const int ss = 2;
  const double radius = truthScene().field.center_circle_radius_m;
  const auto visibility = [&](const cv::Mat& ids) {
    return circleVisibility(lineMask(ids, ss, surface_id::kFirstLine, end_line), camera, pose,
                            radius);
  };
  // The points fall on pixels rounded from the same projection: whole, half, none.
  CHECK(visibility(paintedCircle(camera, pose, ss, 0, 2 * M_PI, circle)) ==
        Approx(1.0).margin(0.01));
  CHECK(visibility(paintedCircle(camera, pose, ss, 0, M_PI, circle)) == Approx(0.5).margin(0.02));
  CHECK(visibility(paintedCircle(camera, pose, ss, 0, 2 * M_PI, surface_id::kFirstRobot)) == 0.0);
  // Where the halfway line crosses the circle its samples show the line: the circle is seen.
  cv::Mat crossed = paintedCircle(camera, pose, ss, 0, 2 * M_PI, circle);
  const cv::Mat line_at_crossings =
      paintedCircle(camera, pose, ss, 0.45 * M_PI, 0.55 * M_PI, halfway) |
      paintedCircle(camera, pose, ss, 1.45 * M_PI, 1.55 * M_PI, halfway);
  line_at_crossings.copyTo(crossed, line_at_crossings != 0);
  CHECK(visibility(crossed) == Approx(1.0).margin(0.01));
}

TEST_CASE("a scene's objects: the body first, then robots, goals, ball and clutter as placed") {
  const Scene& scene = truthScene();
  const std::vector<SceneObject> objects = sceneObjects(scene);
  REQUIRE(!objects.empty());
  CHECK(objects.front().id == surface_id::kOwnBody);
  CHECK(objects.front().moves_with_camera);
  std::size_t robots = 0, goals = 0;
  for (const SceneObject& o : objects) {
    CHECK(!o.mesh.vertices.empty());
    if (o.id >= surface_id::kFirstRobot && o.id < surface_id::kFirstRobot + scene.robots.size()) {
      const PlacedAsset& r = scene.robots[o.id - surface_id::kFirstRobot];
      CHECK((o.field_from_model.block<2, 1>(0, 3) - r.field_from_asset.t).norm() < 1e-12);
      CHECK(o.per_frame.size() == r.poses_per_frame.size());
      ++robots;
    }
    if (o.id == surface_id::kGoal) {
      // On a goal line, the mouth (the asset's +x) towards the field's center.
      CHECK(std::abs(std::abs(o.field_from_model(0, 3)) - scene.field.length_m / 2) < 1e-12);
      CHECK(o.field_from_model(0, 0) * o.field_from_model(0, 3) < 0);
      ++goals;
    }
  }
  CHECK(robots == scene.robots.size());
  CHECK(goals == (scene.goal_asset.empty() ? 0u : 2u));
  Mesh ball;
  appendSphere(ball, 0.11, {1, 1, 1});
  CHECK(ball.vertices.size() == 12 * 24 * 6);
  for (const Vertex& v : ball.vertices) {
    CHECK(std::hypot(v.position[0], v.position[1], v.position[2]) == Approx(0.11).epsilon(1e-6));
  }
}

TEST_CASE("the sensor's gain is the exposure, darkened towards the rim by the vignetting") {
  const OmniCamera camera(truthScene().mirror);
  SensorEffects sensor;
  sensor.exposure = 1.2;
  sensor.vignetting = 0.3;
  const cv::Mat gain = sensorGain(sensor, camera);
  REQUIRE(gain.size() == cv::Size(camera.spec().width, camera.spec().height));
  const Eigen::Vector2d c = camera.center();
  const int u0 = static_cast<int>(std::lround(c.x())), v0 = static_cast<int>(std::lround(c.y()));
  CHECK(gain.at<cv::Vec3f>(v0, u0)[0] == Approx(1.2).margin(1e-4));
  const int rim = static_cast<int>(camera.rimRadiusPx());
  CHECK(gain.at<cv::Vec3f>(v0, u0 + rim)[1] == Approx(1.2 * (1 - 0.3)).epsilon(0.01));
  CHECK(gain.at<cv::Vec3f>(0, 0)[2] == Approx(1.2 * 0.7).epsilon(1e-6));  // beyond the rim
}

// The renderer against the models it is built from: every line pixel it marks lies on a
// painted line of the field model, the lines the mirror model projects are marked, robots
// hide what they stand on, and the same scene gives the same bytes.

#include "omnipitch/sim/omni_renderer.hpp"

#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>

#include "omnipitch/field/field_model.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/sim/mesh.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

// The standard scene with nothing on the field but the camera robot: no occluders but its
// own body, no sensor noise, so that the mask is the field model's alone.
Scene bareScene() {
  Scene s = loadScene(test::sourcePath("scenes/standard.json"));
  s.robots.clear();
  s.clutter.clear();
  s.ball_m.reset();
  s.goal_asset.clear();
  s.sensor = SensorEffects{1.0, 0.0, 0.0, 0.0, 0.0, 0};
  return s;
}

const Pose2 kPoses[] = {Pose2(0.5, 0.3, 0.17), Pose2(-6.0, -4.0, 2.1), Pose2(8.0, 5.0, -1.0)};

// The floor distance one pixel spans around (u, v): the larger step to its right and
// lower neighbours. Zero where a neighbour sees no floor.
double footprintM(const OmniCamera& cam, int u, int v) {
  const auto p = cam.pixelToFloor({double(u), double(v)});
  const auto pu = cam.pixelToFloor({u + 1.0, double(v)});
  const auto pv = cam.pixelToFloor({double(u), v + 1.0});
  if (!p || !pu || !pv) return 0.0;
  return std::max((*pu - *p).norm(), (*pv - *p).norm());
}

bool blockHas(const cv::Mat& ids, int ss, int u, int v, std::uint16_t lo, std::uint16_t hi) {
  for (int j = v * ss; j < (v + 1) * ss; ++j) {
    for (int i = u * ss; i < (u + 1) * ss; ++i) {
      const std::uint16_t id = ids.at<std::uint16_t>(j, i);
      if (id >= lo && id < hi) return true;
    }
  }
  return false;
}

void saveOnFailure(bool ok, const RenderedFrame& f, const std::string& name) {
  if (ok) return;
  const auto dir = test::scratchDir("renderer_failure_" + name);
  cv::imwrite((dir / "frame.png").string(), f.image);
  cv::imwrite((dir / "mask.png").string(), f.line_mask);
  std::printf("wrote the failing frame to %s\n", dir.string().c_str());
}

}  // namespace

TEST_CASE("line mask pixels back-project onto painted lines", "[gl]") {
  // Within half a line width plus one pixel's footprint of a field line, i.e. a paint
  // distance of at most one footprint; for the ideal mounting and a misaligned one
  // (exact reflection, no single viewpoint).
  const bool misaligned = GENERATE(false, true);
  Scene scene = bareScene();
  if (misaligned) {
    scene.mirror.mounting.tilt_rad = 1.0 * M_PI / 180;
    scene.mirror.mounting.tilt_azimuth_rad = 0.6;
    scene.mirror.mounting.camera_offset_m = {0.002, -0.001, 0.0};
  }
  OmniRenderer renderer(scene);
  const OmniCamera cam(scene.mirror);
  const FieldModel field(scene.field);
  for (const Pose2& pose : kPoses) {
    const RenderedFrame f = renderer.render(pose, 0);
    int marked = 0, on_paint = 0;
    for (int v = 0; v < f.line_mask.rows; ++v) {
      for (int u = 0; u < f.line_mask.cols; ++u) {
        if (!f.line_mask.at<std::uint8_t>(v, u)) continue;
        // A pixel astride the rim is marked by its samples inside; its center is off the mirror.
        if ((Eigen::Vector2d(u, v) - cam.center()).norm() > cam.rimRadiusPx()) continue;
        const auto floor = cam.pixelToFloor({double(u), double(v)});
        REQUIRE(floor);
        ++marked;
        if (field.distanceToNearestPaint(pose * *floor) <= footprintM(cam, u, v) + 1e-9) ++on_paint;
      }
    }
    std::printf(
        "%s mounting, pose (%.1f, %.1f): %d mask pixels, %.3f%% within a footprint of paint\n",
        misaligned ? "misaligned" : "ideal", pose.x(), pose.y(), marked, 100.0 * on_paint / marked);
    CHECK(marked > 2000);
    CHECK(on_paint == marked);
    saveOnFailure(on_paint == marked, f, "precision");
  }
}

TEST_CASE("field-line points the mirror model projects land on mask pixels", "[gl]") {
  const Scene scene = bareScene();
  OmniRenderer renderer(scene);
  const OmniCamera cam(scene.mirror);
  const FieldModel field(scene.field);
  // Points every 2 cm along every centerline (disks: their centers).
  std::vector<Eigen::Vector2d> points;
  for (const LineElement& e : field.elements()) {
    if (const auto* s = std::get_if<Segment>(&e.shape)) {
      const int n = static_cast<int>((s->b - s->a).norm() / 0.02);
      for (int i = 0; i <= n; ++i) points.push_back(s->a + (s->b - s->a) * i / n);
    } else if (const auto* a = std::get_if<Arc>(&e.shape)) {
      const int n = static_cast<int>(a->sweep_rad * a->radius_m / 0.02);
      for (int i = 0; i <= n; ++i) {
        const double phi = a->start_rad + a->sweep_rad * i / n;
        points.push_back(a->center + a->radius_m * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
      }
    } else {
      points.push_back(std::get<Disk>(e.shape).center);
    }
  }
  for (const Pose2& pose : kPoses) {
    const RenderedFrame f = renderer.render(pose, 0, true);
    const Pose2 robot_from_field = pose.inverse();
    int projected = 0, hit = 0;
    for (const Eigen::Vector2d& p : points) {
      const auto px = cam.floorToPixel(robot_from_field * p);
      if (!px) continue;
      const int u = int(std::lround(px->x())), v = int(std::lround(px->y()));
      // Not occluded: no sample of the pixel shows the camera robot's own body.
      if (blockHas(f.sample_ids, scene.supersample, u, v, surface_id::kOwnBody,
                   surface_id::kOwnBody + 1))
        continue;
      ++projected;
      if (f.line_mask.at<std::uint8_t>(v, u)) ++hit;
    }
    const double recall = double(hit) / projected;
    std::printf("pose (%.1f, %.1f): %d line points seen, %.2f%% on mask pixels\n", pose.x(),
                pose.y(), projected, 100 * recall);
    CHECK(projected > 1000);
    CHECK(recall >= 0.95);
    saveOnFailure(recall >= 0.95, f, "recall");
  }
}

TEST_CASE("a robot standing on a line removes its pixels from the mask", "[gl]") {
  Scene scene = bareScene();
  const Pose2 camera_pose(-3.0, 1.0, 0.3);
  const Eigen::Vector2d on_center_line(0.0, 3.0);
  OmniRenderer without(scene);
  scene.robots.push_back({test::sourcePath("scenes/assets/msl_robot.gltf"),
                          Pose2(on_center_line.x(), on_center_line.y(), 0.4),
                          {}});
  OmniRenderer with(scene);
  const OmniCamera cam(scene.mirror);
  const RenderedFrame a = without.render(camera_pose, 0);
  const RenderedFrame b = with.render(camera_pose, 0);
  // Center-line points under the robot's 0.5 m footprint.
  int visible_before = 0, visible_after = 0;
  for (double y = on_center_line.y() - 0.2; y <= on_center_line.y() + 0.2; y += 0.01) {
    const auto px = cam.floorToPixel(camera_pose.inverse() * Eigen::Vector2d(0.0, y));
    REQUIRE(px);
    const int u = int(std::lround(px->x())), v = int(std::lround(px->y()));
    visible_before += a.line_mask.at<std::uint8_t>(v, u) ? 1 : 0;
    visible_after += b.line_mask.at<std::uint8_t>(v, u) ? 1 : 0;
  }
  CHECK(visible_before >= 38);  // of 41 points
  CHECK(visible_after == 0);
  CHECK(cv::countNonZero(b.line_mask) < cv::countNonZero(a.line_mask));
}

TEST_CASE("a person on a line hides it under the legs only, a box of its size hides all", "[gl]") {
  // The person stands on the center line, shoulders along it, 1.5 m from the camera: the
  // line shows between and beside its legs; under a box of the same size it is gone.
  const Pose2 camera_pose(-1.5, 3.0, 0.0);
  const auto visibleShare = [&](std::optional<Posture> person) {
    Scene scene = bareScene();
    scene.clutter.push_back({{0.0, 3.0}, {0.3, 0.5, 1.75}, 0.0, {0.2, 0.2, 0.3}, person});
    OmniRenderer renderer(scene);
    const RenderedFrame f = renderer.render(camera_pose, 0);
    const OmniCamera cam(scene.mirror);
    int points = 0, visible = 0;
    for (double y = 2.76; y <= 3.24; y += 0.01) {
      const auto px = cam.floorToPixel(camera_pose.inverse() * Eigen::Vector2d(0.0, y));
      REQUIRE(px);
      ++points;
      visible +=
          f.line_mask.at<std::uint8_t>(int(std::lround(px->y())), int(std::lround(px->x()))) != 0;
    }
    return double(visible) / points;
  };
  const double box = visibleShare(std::nullopt), person = visibleShare(Posture::kStanding);
  std::printf("the center line under a person's box: %.0f %% in view; under the person: %.0f %%\n",
              100 * box, 100 * person);
  CHECK(box == 0.0);
  CHECK(person >= 0.3);
  CHECK(person <= 0.8);  // its legs hide some
}

TEST_CASE("robots on the center circle lower its visibility", "[gl]") {
  Scene scene = bareScene();
  const Pose2 camera_pose(-4.0, 0.0, 0.0);
  OmniRenderer open(scene);
  const double free_view = open.render(camera_pose, 0).circle_visible;
  for (const double phi : {M_PI / 2, M_PI, -M_PI / 2}) {
    const double r = scene.field.center_circle_radius_m;
    scene.robots.push_back({test::sourcePath("scenes/assets/msl_robot.gltf"),
                            Pose2(r * std::cos(phi), r * std::sin(phi), phi),
                            {}});
  }
  OmniRenderer blocked(scene);
  const double hidden_view = blocked.render(camera_pose, 0).circle_visible;
  std::printf("circle visible: %.3f free, %.3f with three robots on it\n", free_view, hidden_view);
  CHECK(free_view > 0.9);
  CHECK(hidden_view < free_view - 0.1);
}

TEST_CASE("a moving robot stands at its pose of each frame", "[gl]") {
  Scene scene = bareScene();
  const Pose2 camera_pose(-4.0, 0.0, 0.0);
  // Frame 0: on the circle between the camera and the center; frame 1: behind the camera.
  PlacedAsset robot{test::sourcePath("scenes/assets/msl_robot.gltf"), Pose2(), {}};
  robot.poses_per_frame = {Pose2(-2.0, 0.0, 0.0), Pose2(-6.0, 0.0, 0.0)};
  scene.robots.push_back(robot);
  OmniRenderer renderer(scene);
  const double on_circle = renderer.render(camera_pose, 0).circle_visible;
  const double away = renderer.render(camera_pose, 1).circle_visible;
  // Frame 2 wraps around to the first pose.
  const double wrapped = renderer.render(camera_pose, 2).circle_visible;
  std::printf("circle visible: %.3f robot on it, %.3f robot away\n", on_circle, away);
  CHECK(away > 0.9);
  CHECK(on_circle < away - 0.05);
  CHECK(wrapped == on_circle);
}

TEST_CASE("same scene, seed and frame give the same bytes", "[gl]") {
  const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  OmniRenderer first(scene);
  OmniRenderer second(scene);
  const Pose2 pose = scene.trajectory.at(100);
  const RenderedFrame a = first.render(pose, 100);
  const RenderedFrame b = second.render(pose, 100);
  std::vector<unsigned char> pa, pb;
  REQUIRE(cv::imencode(".png", a.image, pa));
  REQUIRE(cv::imencode(".png", b.image, pb));
  CHECK(pa == pb);
  CHECK(cv::countNonZero(a.line_mask != b.line_mask) == 0);
  CHECK(a.circle_visible == b.circle_visible);
  // Another frame index draws other noise.
  const RenderedFrame c = first.render(pose, 101);
  CHECK(cv::norm(a.image, c.image, cv::NORM_INF) > 0);
}

TEST_CASE("a frame's bytes do not depend on the frames rendered before it", "[gl]") {
  // The cube keeps what earlier frames drew where this one draws nothing: none of it may
  // reach the image (eval spreads frames, track mode runs them in order).
  const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  OmniRenderer fresh(scene), used(scene);
  const Pose2 pose = scene.trajectory.at(100);
  const RenderedFrame a = fresh.render(pose, 100, true);
  for (const int k : {0, 7, 300, 450, 99}) used.render(scene.trajectory.at(k), k);
  const RenderedFrame b = used.render(pose, 100, true);
  const cv::Mat differs = a.image != b.image;  // per channel
  INFO(cv::countNonZero(differs.reshape(1)) << " channel values differ");
  CHECK(cv::countNonZero(differs.reshape(1)) == 0);
  CHECK(cv::countNonZero(a.line_mask != b.line_mask) == 0);
  CHECK(cv::countNonZero(a.sample_ids != b.sample_ids) == 0);
}

TEST_CASE("a broken asset fails the renderer with the file's name", "[gl]") {
  Scene scene = bareScene();
  const auto dir = test::scratchDir("renderer_broken_asset");
  const std::string asset = (dir / "empty.gltf").string();
  std::FILE* f = std::fopen(asset.c_str(), "w");
  std::fputs(R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": []}]})", f);
  std::fclose(f);
  scene.goal_asset = asset;
  REQUIRE_THROWS_WITH(OmniRenderer(scene), Catch::Matchers::Contains(asset) &&
                                               Catch::Matchers::Contains("no triangles"));
}

TEST_CASE("the occlusion scenes hide about the fraction of the circle they are named for", "[gl]") {
  // Robots were placed by hand to hide about 25, 50, 75 and 100 %: within 5 points.
  constexpr double kTolerance = 0.05;
  double previous = 1.0;
  for (const int hidden_pct : {25, 50, 75, 100}) {
    const Scene scene = loadScene(
        test::sourcePath("scenes/occlusion/circle_" + std::to_string(hidden_pct) + ".json"));
    OmniRenderer renderer(scene);
    const double visible = renderer.render(scene.trajectory.at(0), 0).circle_visible;
    std::printf("circle_%d.json: %.1f %% of the circle visible\n", hidden_pct, 100 * visible);
    CHECK(std::abs((1.0 - visible) - hidden_pct / 100.0) <= kTolerance);
    CHECK(visible < previous);
    previous = visible;
  }
}

TEST_CASE("mirror struts are dark bars fixed in the image that hide the lines behind them",
          "[gl]") {
  Scene scene = bareScene();
  const Pose2 pose(0.5, 0.3, 0.17);  // the center circle all around
  OmniRenderer plain(scene);
  scene.struts.azimuths_rad = {0.0, M_PI / 2};  // towards +u and +v
  scene.struts.width_px = 8.0;
  OmniRenderer strutted(scene);
  const RenderedFrame a = plain.render(pose, 0), b = strutted.render(pose, 0);
  const OmniCamera cam(scene.mirror);
  const int cu = int(std::lround(cam.center().x())), cv_ = int(std::lround(cam.center().y()));
  int line_pixels_hidden = 0;
  for (int d = 100; d < 300; ++d) {
    for (const auto& [u, v] : {std::pair{cu + d, cv_}, std::pair{cu, cv_ + d}}) {
      // On the bar: the strut's color (2 % grey) and no line.
      CHECK(b.image.at<cv::Vec3b>(v, u)[1] <= 8);
      CHECK(b.line_mask.at<std::uint8_t>(v, u) == 0);
      line_pixels_hidden += a.line_mask.at<std::uint8_t>(v, u) != 0;
    }
  }
  CHECK(line_pixels_hidden > 0);  // the circle crosses both bars
  // Off the bars the frame is the same.
  CHECK(b.image.at<cv::Vec3b>(cv_ - 150, cu - 150) == a.image.at<cv::Vec3b>(cv_ - 150, cu - 150));
  CHECK(b.circle_visible < a.circle_visible);
}

TEST_CASE("uneven floor light darkens the floor and worn paint lowers the lines' contrast",
          "[gl]") {
  Scene scene = bareScene();
  const Pose2 pose(-3.0, 1.0, 0.3);
  const RenderedFrame even = OmniRenderer(scene).render(pose, 0);
  // Mean green of the pixels of a mask (the lines, or the floor near them but off them).
  const auto mean_green = [](const RenderedFrame& f, const cv::Mat& where) {
    cv::Mat channels[3];
    cv::split(f.image, channels);
    return cv::mean(channels[1], where)[0];
  };
  cv::Mat near_lines;
  cv::dilate(even.line_mask, near_lines, cv::Mat::ones(9, 9, CV_8U));
  const cv::Mat floor_near = near_lines & ~even.line_mask;

  Scene dim = scene;
  dim.floor_light = {0.3, 4.0};
  const RenderedFrame lit = OmniRenderer(dim).render(pose, 0);
  // The light's factor averages about (0.3 + 1) / 2 over the floor.
  CHECK(mean_green(lit, floor_near) < 0.8 * mean_green(even, floor_near));
  CHECK(mean_green(lit, floor_near) > 0.3 * mean_green(even, floor_near));

  Scene worn = scene;
  worn.colors.line_wear = 0.9;
  const RenderedFrame w = OmniRenderer(worn).render(pose, 0);
  const double contrast_new = mean_green(even, even.line_mask) - mean_green(even, floor_near);
  const double contrast_worn = mean_green(w, even.line_mask) - mean_green(w, floor_near);
  CHECK(contrast_worn < 0.75 * contrast_new);
  CHECK(contrast_worn > 0.0);  // worn, not gone
  // The carpet itself is untouched by the wear.
  CHECK(mean_green(w, floor_near) == Approx(mean_green(even, floor_near)).epsilon(0.02));
}

TEST_CASE(
    "sensor noise has the scene's sigma and is unrelated between neighbours, channels "
    "and frames",
    "[gl]") {
  // The same view rendered without noise and with sigma = 4 grey levels at two frame
  // indices: the differences are the noise, plus the 8-bit rounding of both images
  // (variance 1/12 each). Pixels near black or white are left out (clipping).
  constexpr double kSigma = 4.0;
  Scene clean_scene = bareScene();
  clean_scene.sensor = SensorEffects{1.0, 0.2, 0.5, 0.0, 0.0, 0};
  Scene noisy_scene = clean_scene;
  noisy_scene.sensor.noise_sigma = kSigma;
  OmniRenderer clean(clean_scene), noisy(noisy_scene);
  const Pose2 pose(0.5, 0.3, 0.17);
  cv::Mat n0, n1;
  cv::subtract(noisy.render(pose, 0).image, clean.render(pose, 0).image, n0, cv::noArray(), CV_32F);
  cv::subtract(noisy.render(pose, 1).image, clean.render(pose, 1).image, n1, cv::noArray(), CV_32F);
  const cv::Mat c = clean.render(pose, 0).image;
  double sum = 0, sum2 = 0, beyond_2_sigma = 0, right = 0, channel = 0, frames = 0;
  long count = 0;
  for (int v = 0; v < c.rows; ++v) {
    for (int u = 0; u + 1 < c.cols; ++u) {
      const cv::Vec3b p = c.at<cv::Vec3b>(v, u), q = c.at<cv::Vec3b>(v, u + 1);
      bool unclipped = true;
      for (int k = 0; k < 3; ++k)
        unclipped = unclipped && p[k] >= 24 && p[k] <= 231 && q[k] >= 24 && q[k] <= 231;
      if (!unclipped) continue;
      const cv::Vec3f a = n0.at<cv::Vec3f>(v, u), b = n0.at<cv::Vec3f>(v, u + 1),
                      f = n1.at<cv::Vec3f>(v, u);
      for (int k = 0; k < 3; ++k) {
        sum += a[k];
        sum2 += a[k] * a[k];
        beyond_2_sigma += std::abs(a[k]) > 2 * kSigma + 0.5 ? 1 : 0;  // past the rounding
        right += a[k] * b[k];
        frames += a[k] * f[k];
      }
      channel += a[0] * a[1] + a[1] * a[2];
      ++count;
    }
  }
  const double n = 3.0 * count;
  const double mean = sum / n, var = sum2 / n - mean * mean;
  const double expected_sd = std::sqrt(kSigma * kSigma + 1.0 / 6.0);
  std::printf(
      "noise over %ld pixels: mean %.4f, sd %.4f (expected %.4f), beyond 2 sigma "
      "%.3f %%, correlation right %.4f, channel %.4f, frame %.4f\n",
      count, mean, std::sqrt(var), expected_sd, 100 * beyond_2_sigma / n, right / n / var,
      channel / (2 * count) / var, frames / n / var);
  REQUIRE(count > 200000);
  // The clean image's own rounding is not centred (its fractions are not uniform): it moves
  // the mean by about 0.02 levels, with cv::RNG's normal fill as with this generator.
  CHECK(std::abs(mean) < 0.05);
  CHECK(std::abs(std::sqrt(var) / expected_sd - 1.0) < 0.01);
  // P(|N| > 2 sigma + 0.5 level) for sigma 4: 2 Q(2.125) = 3.36 %, a little more with the
  // rounding.
  CHECK(std::abs(100 * beyond_2_sigma / n - 3.4) < 0.3);
  CHECK(std::abs(right / n / var) < 0.01);
  CHECK(std::abs(channel / (2 * count) / var) < 0.01);
  CHECK(std::abs(frames / n / var) < 0.01);
}

TEST_CASE("an exposure is the mean of its instants' renderings, its truth the middle one's",
          "[gl]") {
  // 10 ms around frame 5 of a path turning 360 deg/s at 30 frames/s: instants 5 ms before
  // and after, 0.15 of the way to the neighbouring frames' poses.
  Scene scene = loadScene(test::sourcePath("scenes/tracking/fast_turns.json"));
  scene.robots.clear();
  scene.sensor = SensorEffects{1.0, 0.0, 0.0, 0.0, 0.01, 3};
  const int i = 5;
  const std::vector<Pose2>& path = scene.trajectory;
  OmniRenderer blurred(scene);
  const RenderedFrame b = blurred.render(path[i], i);
  CHECK(blurred.lastTiming().instants == 3);
  Scene sharp_scene = scene;
  sharp_scene.sensor.exposure_s = 0;
  OmniRenderer sharp(sharp_scene);
  const auto towards = [](const Pose2& a, const Pose2& c, double w) {
    return Pose2(a.x() + w * (c.x() - a.x()), a.y() + w * (c.y() - a.y()),
                 a.theta + w * wrapAngle(c.theta - a.theta));
  };
  const RenderedFrame middle = sharp.render(path[i], i);
  cv::Mat mean = cv::Mat::zeros(middle.image.size(), CV_32FC3);
  for (const Pose2& p :
       {towards(path[i], path[i - 1], 0.15), path[i], towards(path[i], path[i + 1], 0.15)})
    cv::accumulate(sharp.render(p, i).image, mean);
  mean /= 3.0;
  cv::Mat got;
  b.image.convertTo(got, CV_32FC3);
  // The renderer averages the samples before the sensor rounds them; the test after: a
  // level apart at most.
  CHECK(cv::norm(got, mean, cv::NORM_INF) <= 1.0 + 1e-3);
  CHECK(cv::countNonZero(b.line_mask != middle.line_mask) == 0);
  CHECK(b.circle_visible == middle.circle_visible);
  CHECK(cv::norm(b.image, middle.image, cv::NORM_INF) > 20);  // it is blurred
  // Without an exposure, or at a pose off the path, one instant.
  sharp.render(path[i], i);
  CHECK(sharp.lastTiming().instants == 1);
  blurred.render(Pose2(0, 0, 0), i);
  CHECK(blurred.lastTiming().instants == 1);
}

namespace {

// Ten frames of the camera robot standing at the center, a robot crossing 2 m in front of
// it from y0_m by step_m a frame, the shutter open one frame time.
Scene crossingRobot(double y0_m, double step_m) {
  Scene scene = bareScene();
  scene.trajectory.assign(10, Pose2(0, 0, 0));
  PlacedAsset robot;
  robot.asset_path = test::sourcePath("scenes/assets/msl_robot.gltf");
  for (int k = 0; k < 10; ++k) robot.poses_per_frame.push_back(Pose2(2.0, y0_m + step_m * k, 0.5));
  robot.field_from_asset = robot.poses_per_frame[0];
  scene.robots = {robot};
  scene.sensor.exposure_s = 1.0 / scene.fps;
  return scene;
}

}  // namespace

TEST_CASE("during an exposure a moving robot stands between its frames' poses", "[gl]") {
  // The camera robot stands still; a robot crosses 2 m in front of it at 0.3 m a frame.
  // Three instants over one frame time: the robot half a frame back, at its pose, half a
  // frame on, each the same as a robot placed there for good.
  Scene scene = crossingRobot(-1.5, 0.3);
  scene.sensor.exposure_instants = 3;
  const int i = 4;
  OmniRenderer blurred(scene);
  const RenderedFrame b = blurred.render(scene.trajectory[i], i);
  REQUIRE(blurred.lastTiming().instants == 3);
  cv::Mat mean = cv::Mat::zeros(b.image.size(), CV_32FC3);
  for (const double y : {-1.5 + 0.3 * (i - 0.5), -1.5 + 0.3 * i, -1.5 + 0.3 * (i + 0.5)}) {
    Scene still = scene;
    still.sensor.exposure_s = 0;
    still.robots[0].poses_per_frame.clear();
    still.robots[0].field_from_asset = Pose2(2.0, y, 0.5);
    OmniRenderer r(still);
    cv::accumulate(r.render(scene.trajectory[i], i).image, mean);
  }
  mean /= 3.0;
  cv::Mat got;
  b.image.convertTo(got, CV_32FC3);
  CHECK(cv::norm(got, mean, cv::NORM_INF) <= 1.0 + 1e-3);
}

TEST_CASE("the exposure's automatic instants follow the other robots' motion too", "[gl]") {
  // The camera robot stands still: its own motion asks for one instant. A robot crossing
  // 2 m in front of it moves in the image; the count is at least one more than the pixels
  // its middle moves over the exposure (the mirror model's projection of its two ends).
  Scene scene = crossingRobot(-0.2, 0.05);
  scene.sensor.exposure_instants = 0;
  const int i = 4;
  const std::shared_ptr<const CameraModel> camera = sceneCamera(scene);
  const auto a = camera->floorToPixel(Eigen::Vector2d(2.0, -0.2 + 0.05 * (i - 0.5)));
  const auto b = camera->floorToPixel(Eigen::Vector2d(2.0, -0.2 + 0.05 * (i + 0.5)));
  REQUIRE(a);
  REQUIRE(b);
  const double smear_px = (*a - *b).norm();
  OmniRenderer moving(scene);
  moving.render(scene.trajectory[i], i);
  const int instants = moving.lastTiming().instants;
  std::printf("a robot moving %.1f px in the exposure: %d instants\n", smear_px, instants);
  CHECK(smear_px > 2.0);  // it moves, and less than the cap of 15 allows
  CHECK(smear_px < 12.0);
  CHECK(instants >= 1 + std::ceil(smear_px));
  CHECK(instants % 2 == 1);
  // Standing still, nothing moves: the frame is one instant.
  Scene still = scene;
  still.robots[0].poses_per_frame.assign(10, scene.robots[0].poses_per_frame[i]);
  OmniRenderer standing(still);
  standing.render(still.trajectory[i], i);
  CHECK(standing.lastTiming().instants == 1);
}

// Two renderers of one scene, drawing it as `reference` sets and as `change` sets, judged by
// the bars for a new image (the issue "Speed by design"): the line masks agree on 99.5 % of
// the line pixels or more, the mean grey difference is 1.5 levels or less, circle_visible
// within 0.01, over frames 0, 150, 300 and 450 of standard.json and lab6x4.json.
namespace {
void checkRendersAlike(const std::function<void(Scene*)>& reference,
                       const std::function<void(Scene*)>& change) {
  for (const char* path : {"scenes/standard.json", "scenes/lab6x4.json"}) {
    Scene scene = loadScene(test::sourcePath(path));
    reference(&scene);
    OmniRenderer before(scene);
    change(&scene);
    OmniRenderer after(scene);
    long line_pixels = 0, agree = 0;
    double grey = 0, circle_difference = 0;
    for (const int i : {0, 150, 300, 450}) {
      const Pose2& pose =
          scene.trajectory.at(static_cast<std::size_t>(i) % scene.trajectory.size());
      const RenderedFrame a = before.render(pose, i), b = after.render(pose, i);
      line_pixels += cv::countNonZero(a.line_mask);
      agree += cv::countNonZero(a.line_mask & b.line_mask);
      cv::Mat ga, gb, d;
      cv::cvtColor(a.image, ga, cv::COLOR_BGR2GRAY);
      cv::cvtColor(b.image, gb, cv::COLOR_BGR2GRAY);
      cv::absdiff(ga, gb, d);
      grey += cv::mean(d)[0] / 4;
      circle_difference =
          std::max(circle_difference, std::abs(a.circle_visible - b.circle_visible));
    }
    INFO(path << ": " << agree << " of " << line_pixels << " line pixels, grey " << grey
              << ", circle_visible " << circle_difference);
    REQUIRE(line_pixels > 10000);
    CHECK(agree >= 0.995 * line_pixels);
    CHECK(grey <= 1.5);
    CHECK(circle_difference <= 0.01);
  }
}
}  // namespace

// floor_shading "baked" (PaintDistanceTexture): the floor as the analytic warp shades it.
// Measured on 60 frames each of standard, occlusion/stress_drive, robustness/lab_like and
// lab6x4: 99.99-100.00 %, 0.000-0.001 levels and 0.000 (docs/renderer.md).
TEST_CASE("the baked paint distance renders the analytic warp's floor", "[gl]") {
  checkRendersAlike([](Scene* s) { s->floor_shading = FloorShading::kAnalytic; },
                    [](Scene* s) { s->floor_shading = FloorShading::kBaked; });
}

// cube_faces "fitted": each face as many texels as its samples need (768 x 1792 at the sides
// for the default mirror instead of 1920 x 1920) draws the objects as the square faces do,
// their edges moved by under a texel. Measured on the four scenes above: 99.79-99.90 % of the
// line pixels alike, 0.033-0.045 levels, circle_visible within 0.008 (docs/renderer.md).
TEST_CASE("fitted cube faces render what the square faces do", "[gl]") {
  checkRendersAlike([](Scene* s) { s->cube_faces = CubeFaces::kSquare; },
                    [](Scene* s) { s->cube_faces = CubeFaces::kFitted; });
  Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  scene.cube_faces = CubeFaces::kFitted;
  const OmniRenderer fitted(scene);
  CHECK(fitted.cubeFaceTexels()[0] == std::array<int, 2>{768, 1792});
  CHECK(fitted.cubeFaceTexels()[4] == std::array<int, 2>{0, 0});  // nothing above
  scene.cube_faces = CubeFaces::kSquare;
  CHECK(OmniRenderer(scene).cubeFaceTexels()[0] == std::array<int, 2>{1920, 1920});
}

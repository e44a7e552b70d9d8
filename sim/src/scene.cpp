#include "omnipitch/sim/scene.hpp"

#include <fmt/format.h>

#include <cassert>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/mirror/camera_spec.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/sim/mesh.hpp"

namespace omnipitch {
namespace {

namespace fs = std::filesystem;

std::string resolve(const fs::path& base_dir, const std::string& p) {
  const fs::path path(p);
  return (path.is_absolute() ? path : base_dir / path).lexically_normal().string();
}

// [r, g, b], each in [0, max] (a colour: 1; a gain per channel: more).
Eigen::Vector3d color3(JsonObjectReader& r, const std::string& key, const Eigen::Vector3d& fallback,
                       double max = 1.0) {
  if (!r.has(key)) return fallback;
  const std::vector<double> v = r.numbers(key);
  if (v.size() != 3) r.fail(key, "expected [r, g, b]");
  for (double c : v) {
    if (!(c >= 0.0 && c <= max))
      r.fail(key, max == 1.0 ? "color components must be in [0, 1]"
                             : "each component must be in [0, " +
                                   std::to_string(static_cast<int>(max)) + "]");
  }
  return {v[0], v[1], v[2]};
}

Pose2 pose3(JsonObjectReader& r, const std::string& key, const std::vector<double>& v) {
  if (v.size() != 3) r.fail(key, "expected a pose [x_m, y_m, theta_deg]");
  return Pose2(v[0], v[1], v[2] * kRadPerDeg);
}

// Poses are lists of [x, y, theta_deg]; returns them with their index for messages.
std::vector<Pose2> poseList(JsonObjectReader& r, const std::string& key,
                            const nlohmann::json& array) {
  if (!array.is_array() || array.empty())
    r.fail(key, "expected a non-empty list of [x_m, y_m, theta_deg]");
  std::vector<Pose2> out;
  for (std::size_t i = 0; i < array.size(); ++i) {
    const auto& p = array[i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
        !p[2].is_number()) {
      r.fail(key, "element " + std::to_string(i) + " is not [x_m, y_m, theta_deg]: " + p.dump());
    }
    out.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>() * kRadPerDeg);
  }
  return out;
}

double positive(JsonObjectReader& r, const std::string& key, double fallback) {
  const double v = r.number(key, fallback);
  if (!(v > 0.0)) r.fail(key, "expected a number > 0, got " + std::to_string(v));
  return v;
}

double nonNegative(JsonObjectReader& r, const std::string& key, double fallback) {
  const double v = r.number(key, fallback);
  if (!(v >= 0.0)) r.fail(key, "expected a number >= 0, got " + std::to_string(v));
  return v;
}

// The asset must exist and hold triangles; a broken one is reported at the scene's field.
void requireAsset(JsonObjectReader& r, const std::string& key, const std::string& path) {
  if (!fs::is_regular_file(path)) r.fail(key, "asset not found: " + path);
  try {
    loadGltfMesh(path);
  } catch (const SpecError& e) {
    r.fail(key, e.what());
  }
}

}  // namespace

std::vector<Pose2> trajectoryFromWaypoints(const std::vector<Pose2>& waypoints, double speed_m_s,
                                           double turn_rad_s, double fps) {
  std::vector<Pose2> out;
  if (waypoints.empty()) return out;
  out.push_back(waypoints.front());
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const Pose2& a = waypoints[i - 1];
    const Pose2& b = waypoints[i];
    const double dtheta = wrapAngle(b.theta - a.theta);
    const double seconds = std::max((b.t - a.t).norm() / speed_m_s, std::abs(dtheta) / turn_rad_s);
    // Counted in double before any cast: a crawl (5e-7 m/s) or 1e8 frames/s asked for more
    // poses than an int holds, and for hours of expansion.
    const double steps_needed = std::max(1.0, std::ceil(seconds * fps));
    if (!(steps_needed + static_cast<double>(out.size()) <= static_cast<double>(kMaxFrames)))
      throw InputError(fmt::format(
          "waypoints {} to {} take {:.6g} s at {:.6g} frames/s: more than {} frames in all", i - 1,
          i, seconds, fps, kMaxFrames));
    const int steps = static_cast<int>(steps_needed);
    for (int k = 1; k <= steps; ++k)
      out.push_back(interpolate(a, b, static_cast<double>(k) / steps));
  }
  return out;
}

namespace {

// The keys `odometry`, `heading_sensor` and `events` of the scene file `path`.
void readMotionSensors(JsonObjectReader& r, const std::string& path, Scene* s) {
  if (r.has("odometry")) {
    JsonObjectReader o = r.object("odometry");
    OdometryModel m;
    // A noise of a metre per metre travelled, or of a radian per radian turned or per
    // metre, is no odometry any more.
    const auto noise = [&o](const char* key, double fallback, const char* unit) {
      const double v = nonNegative(o, key, fallback);
      if (v > 1.0)
        o.fail(key, std::string("expected 0 .. 1 ") + unit +
                        " (a noise as large as the motion is no odometry)");
      return v;
    };
    m.translation_sigma_per_m =
        noise("translation_sigma_per_m", m.translation_sigma_per_m, "m per m");
    m.rotation_sigma_per_rad =
        noise("rotation_sigma_per_rad", m.rotation_sigma_per_rad, "rad per rad");
    m.rotation_sigma_per_m = noise("rotation_sigma_per_m", m.rotation_sigma_per_m, "rad per m");
    m.scale_error = o.number("scale_error", 0.0);
    if (!(m.scale_error > -1 && m.scale_error < 1)) o.fail("scale_error", "expected -1 .. 1");
    m.drift_deg_per_m = o.number("drift_deg_per_m", 0.0);
    if (!(std::abs(m.drift_deg_per_m) <= 90))
      o.fail("drift_deg_per_m", "expected -90 .. 90 degrees per metre");
    if (o.has("slips")) {
      const nlohmann::json& slips = o.raw("slips");
      if (!slips.is_array()) o.fail("slips", "expected a list of {frame, frames, scale}");
      const int frames = static_cast<int>(s->trajectory.size());
      // Each slip lies within the path, so there are at most as many as frames.
      if (slips.size() > static_cast<std::size_t>(frames))
        o.fail("slips", std::to_string(slips.size()) + " slips, more than the path's " +
                            std::to_string(frames) + " frames");
      for (std::size_t i = 0; i < slips.size(); ++i) {
        JsonObjectReader l(slips[i], path, "odometry.slips[" + std::to_string(i) + "]");
        OdometryModel::Slip slip;
        slip.frame = l.integer("frame");
        slip.frames = l.integer("frames", 1);
        slip.scale = nonNegative(l, "scale", slip.scale);
        if (slip.frame < 0 || slip.frame >= frames)
          l.fail("frame", "expected 0 .. " + std::to_string(frames - 1) + " (a frame of the path)");
        if (slip.frames < 1 || slip.frames > frames - slip.frame)
          l.fail("frames", "expected 1 .. " + std::to_string(frames - slip.frame) +
                               " (the slip ends within the path)");
        if (slip.scale > 10) l.fail("scale", "expected 0 .. 10");
        l.finish();
        m.slips.push_back(slip);
      }
    }
    o.finish();
    s->odometry = m;
  }
  if (r.has("heading_sensor")) {
    JsonObjectReader h = r.object("heading_sensor");
    HeadingSensorModel m;
    m.sigma_deg = positive(h, "sigma_deg", m.sigma_deg);
    if (m.sigma_deg > 180)
      h.fail("sigma_deg", "expected > 0 .. 180 degrees (a heading's whole range)");
    m.bias_deg = h.number("bias_deg", 0.0);
    if (!(std::abs(m.bias_deg) <= 180)) h.fail("bias_deg", "expected -180 .. 180");
    h.finish();
    s->heading_sensor = m;
  }
  if (r.has("events")) {
    const nlohmann::json& events = r.raw("events");
    if (!events.is_array()) r.fail("events", "expected a list of {frame, kidnap}");
    const int frames = static_cast<int>(s->trajectory.size());
    for (std::size_t i = 0; i < events.size(); ++i) {
      JsonObjectReader e(events[i], path, "events[" + std::to_string(i) + "]");
      KidnapEvent k;
      k.frame = e.integer("frame");
      if (k.frame < 1 || k.frame >= frames)
        e.fail("frame", "expected 1 .. " + std::to_string(frames - 1) + " (a frame of the path)");
      const nlohmann::json& to = e.raw("kidnap");
      if (to.is_string()) {
        if (to.get<std::string>() != "mirrored")
          e.fail("kidnap", "expected [x_m, y_m, theta_deg] or \"mirrored\"");
      } else {
        k.to = pose3(e, "kidnap", e.numbers("kidnap"));
      }
      e.finish();
      s->kidnaps.push_back(k);
    }
  }
}

// The camera robot: its own body and where it goes (poses, or waypoints driven through).
void readCameraRobot(JsonObjectReader& r, const fs::path& base, Scene* s) {
  JsonObjectReader cam = r.object("camera_robot");
  s->body_asset = resolve(base, cam.string("body_asset"));
  requireAsset(cam, "body_asset", s->body_asset);
  if (cam.has("poses") == cam.has("waypoints")) {
    cam.fail("poses", "give exactly one of 'poses' and 'waypoints'");
  }
  if (cam.has("poses")) {
    s->trajectory = poseList(cam, "poses", cam.raw("poses"));
    if (s->trajectory.size() > static_cast<std::size_t>(kMaxFrames))
      cam.fail("poses", "more than " + std::to_string(kMaxFrames) + " poses");
  } else {
    JsonObjectReader w = cam.object("waypoints");
    const std::vector<Pose2> points = poseList(w, "points", w.raw("points"));
    const double speed = positive(w, "speed_m_s", 1.5);
    const double turn = positive(w, "turn_deg_s", 90.0) * kRadPerDeg;
    s->fps = positive(w, "fps", 30.0);
    w.finish();
    try {
      s->trajectory = trajectoryFromWaypoints(points, speed, turn, s->fps);
    } catch (const InputError& e) {
      cam.fail("waypoints", e.what());
    }
  }
  cam.finish();
}

// Every pose of the camera robot on the field's surroundings: the lines plus the border.
void checkTrajectory(const JsonObjectReader& r, const Scene& s) {
  const double max_x = s.field.length_m / 2 + s.field.border_m;
  const double max_y = s.field.width_m / 2 + s.field.border_m;
  for (std::size_t i = 0; i < s.trajectory.size(); ++i) {
    if (!withinSurroundings(s.field, s.trajectory[i].t)) {
      std::ostringstream msg;
      msg << "pose " << i << " (" << s.trajectory[i].x() << ", " << s.trajectory[i].y()
          << ") is outside the field's surroundings |x| <= " << max_x << ", |y| <= " << max_y;
      r.fail("camera_robot", msg.str());
    }
  }
}

// The other robots: each at a pose, or at one pose a frame.
void readRobots(JsonObjectReader& r, const fs::path& base, const std::string& path, Scene* s) {
  const auto onSurroundings = [&](const Pose2& p) { return withinSurroundings(s->field, p.t); };
  if (r.has("robots")) {
    const nlohmann::json& robots = r.raw("robots");
    if (!robots.is_array()) r.fail("robots", "expected a list of {asset, pose}");
    for (std::size_t i = 0; i < robots.size(); ++i) {
      JsonObjectReader rr(robots[i], path, "robots[" + std::to_string(i) + "]");
      PlacedAsset a;
      a.asset_path = resolve(base, rr.string("asset"));
      requireAsset(rr, "asset", a.asset_path);
      if (rr.has("pose") == rr.has("poses"))
        rr.fail("pose", "give exactly one of 'pose' and 'poses'");
      if (rr.has("pose")) {
        a.field_from_asset = pose3(rr, "pose", rr.numbers("pose"));
        if (!onSurroundings(a.field_from_asset))
          rr.fail("pose", "outside the field's surroundings");
      } else {
        a.poses_per_frame = poseList(rr, "poses", rr.raw("poses"));
        if (a.poses_per_frame.size() != s->trajectory.size()) {
          rr.fail("poses", "expected one pose per frame of the camera robot (" +
                               std::to_string(s->trajectory.size()) + "), got " +
                               std::to_string(a.poses_per_frame.size()));
        }
        for (std::size_t k = 0; k < a.poses_per_frame.size(); ++k) {
          if (!onSurroundings(a.poses_per_frame[k]))
            rr.fail("poses", "pose " + std::to_string(k) + " is outside the field's surroundings");
        }
        a.field_from_asset = a.poses_per_frame.front();
      }
      rr.finish();
      s->robots.push_back(a);
    }
  }
}

// What else stands on the field: the goals, the ball, clutter around it.
void readObjects(JsonObjectReader& r, const fs::path& base, const std::string& path, Scene* s) {
  if (r.has("goal_asset")) {
    s->goal_asset = resolve(base, r.string("goal_asset"));
    requireAsset(r, "goal_asset", s->goal_asset);
  }
  if (r.has("ball")) {
    JsonObjectReader b = r.object("ball");
    const std::vector<double> p = b.numbers("position_m");
    if (p.size() != 2) b.fail("position_m", "expected [x, y]");
    s->ball_m = Eigen::Vector2d(p[0], p[1]);
    s->ball_radius_m = positive(b, "radius_m", s->ball_radius_m);
    b.finish();
  }
  if (r.has("clutter")) {
    const nlohmann::json& clutter = r.raw("clutter");
    if (!clutter.is_array()) r.fail("clutter", "expected a list of boxes");
    for (std::size_t i = 0; i < clutter.size(); ++i) {
      JsonObjectReader c(clutter[i], path, "clutter[" + std::to_string(i) + "]");
      ClutterBox box;
      const std::vector<double> center = c.numbers("center_m");
      const std::vector<double> size = c.numbers("size_m");
      if (center.size() != 2) c.fail("center_m", "expected [x, y]");
      if (size.size() != 3) c.fail("size_m", "expected [length, width, height]");
      for (double v : size) {
        if (!(v > 0.0)) c.fail("size_m", "sizes must be > 0");
      }
      box.center_m = {center[0], center[1]};
      box.size_m = {size[0], size[1], size[2]};
      box.yaw_rad = c.number("yaw_deg", 0.0) * kRadPerDeg;
      box.color = color3(c, "color", {0.5, 0.5, 0.5});
      const std::string shape = c.string("shape", "box");
      box.person = parsePosture(shape);
      if (!box.person && shape != "box")
        c.fail("shape", "'" + shape + "'; expected box, standing, sitting or kneeling");
      c.finish();
      s->clutter.push_back(box);
    }
  }
}

// How it looks: colours, light, the mirror's struts, the sensor.
void readAppearance(JsonObjectReader& r, Scene* s) {
  if (r.has("colors")) {
    JsonObjectReader c = r.object("colors");
    s->colors.carpet = color3(c, "carpet", s->colors.carpet);
    s->colors.carpet_texture = nonNegative(c, "carpet_texture", s->colors.carpet_texture);
    s->colors.lines = color3(c, "lines", s->colors.lines);
    s->colors.line_wear = nonNegative(c, "line_wear", s->colors.line_wear);
    if (s->colors.line_wear > 1.0) c.fail("line_wear", "expected a share in [0, 1]");
    s->colors.outside_mirror = color3(c, "outside_mirror", s->colors.outside_mirror);
    s->colors.sky = color3(c, "sky", s->colors.sky);
    c.finish();
  }
  if (r.has("lighting")) {
    JsonObjectReader l = r.object("lighting");
    s->lighting.azimuth_rad =
        l.number("azimuth_deg", s->lighting.azimuth_rad / kRadPerDeg) * kRadPerDeg;
    s->lighting.elevation_rad =
        l.number("elevation_deg", s->lighting.elevation_rad / kRadPerDeg) * kRadPerDeg;
    if (!(s->lighting.elevation_rad > 0.0 && s->lighting.elevation_rad <= M_PI / 2)) {
      l.fail("elevation_deg", "expected an angle in (0, 90]");
    }
    s->lighting.ambient = nonNegative(l, "ambient", s->lighting.ambient);
    if (s->lighting.ambient > 1.0) l.fail("ambient", "expected a share in [0, 1]");
    l.finish();
  }
  if (r.has("floor_light")) {
    JsonObjectReader l = r.object("floor_light");
    s->floor_light.min = nonNegative(l, "min", s->floor_light.min);
    if (s->floor_light.min > 1.0) l.fail("min", "expected a brightness factor in [0, 1]");
    s->floor_light.cell_m = positive(l, "cell_m", s->floor_light.cell_m);
    l.finish();
  }
  if (r.has("mirror_struts")) {
    JsonObjectReader t = r.object("mirror_struts");
    for (const double a : t.numbers("azimuths_deg"))
      s->struts.azimuths_rad.push_back(a * kRadPerDeg);
    if (s->struts.azimuths_rad.empty()) t.fail("azimuths_deg", "expected one azimuth or more");
    s->struts.width_px = positive(t, "width_px", s->struts.width_px);
    s->struts.from_px = nonNegative(t, "from_px", s->struts.from_px);
    s->struts.color = color3(t, "color", s->struts.color);
    t.finish();
  }
  if (r.has("sensor")) {
    JsonObjectReader c = r.object("sensor");
    s->sensor.exposure = positive(c, "exposure", s->sensor.exposure);
    s->sensor.vignetting = nonNegative(c, "vignetting", s->sensor.vignetting);
    if (s->sensor.vignetting >= 1.0) c.fail("vignetting", "expected a fraction below 1");
    s->sensor.blur_sigma_px = nonNegative(c, "blur_sigma_px", s->sensor.blur_sigma_px);
    s->sensor.exposure_s = nonNegative(c, "exposure_s", s->sensor.exposure_s);
    if (s->sensor.exposure_s > 0.1) c.fail("exposure_s", "expected 0 .. 0.1 s");
    s->sensor.exposure_instants = c.integer("exposure_instants", 0);
    s->sensor.color_gain = color3(c, "color_gain", s->sensor.color_gain, 4.0);
    s->sensor.over_exposure_gain = positive(c, "over_exposure_gain", s->sensor.over_exposure_gain);
    if (s->sensor.over_exposure_gain > 20) c.fail("over_exposure_gain", "expected 0 .. 20");
    s->sensor.over_exposure_from =
        nonNegative(c, "over_exposure_from", s->sensor.over_exposure_from);
    if (!(s->sensor.over_exposure_from < 1.0))
      c.fail("over_exposure_from", "expected a share of the rim's radius below 1");
    s->sensor.focus_blur_rim_px = nonNegative(c, "focus_blur_rim_px", s->sensor.focus_blur_rim_px);
    if (s->sensor.focus_blur_rim_px > 20) c.fail("focus_blur_rim_px", "expected 0 .. 20 px");
    if (s->sensor.exposure_instants < 0 || s->sensor.exposure_instants > kMaxExposureInstants)
      c.fail("exposure_instants",
             "expected 0 (automatic) .. " + std::to_string(kMaxExposureInstants));
    s->sensor.noise_sigma = nonNegative(c, "noise_sigma", s->sensor.noise_sigma);
    c.finish();
  }
}

// The camera: `mirror` (a hyperbolic mirror spec file) or `camera` (a camera file or
// object, camera_spec.hpp), not both.
void readCamera(JsonObjectReader& r, const fs::path& base, Scene* s) {
  if (r.has("mirror") == r.has("camera"))
    r.fail("camera", "expected exactly one of 'mirror' (a hyperbolic mirror spec) and 'camera'");
  if (r.has("mirror")) {
    s->mirror_path = resolve(base, r.string("mirror"));
    s->mirror = loadMirrorSpec(s->mirror_path);
    return;
  }
  const nlohmann::json& given = r.raw("camera");
  SceneCameraSpec c;
  fs::path folder = base;
  if (given.is_string()) {
    c.source = resolve(base, given.get<std::string>());
    c.json = readJsonFile(c.source);
    folder = fs::path(c.source).parent_path();
  } else {
    c.source = r.where("camera");
    c.json = given;
  }
  if (c.json.is_object() && c.json.contains("calibration") && c.json["calibration"].is_string())
    c.json["calibration"] = resolve(folder, c.json["calibration"].get<std::string>());
  s->camera = c;
  sceneCamera(*s);  // checks it now, with the file and field named
}

}  // namespace

std::shared_ptr<const CameraModel> sceneCamera(const Scene& scene) {
  if (!scene.camera) return std::make_shared<OmniCamera>(scene.mirror);
  if (scene.camera->model) return scene.camera->model;
  return cameraFromJson(scene.camera->json, scene.camera->source, ".");
}

Pose2 poseAt(const std::vector<Pose2>& per_frame, int index, double offset) {
  assert(!per_frame.empty());
  const auto n = static_cast<long>(per_frame.size());
  const auto at = [&](long k) -> const Pose2& {
    return per_frame[static_cast<std::size_t>(((k % n) + n) % n)];
  };
  const Pose2& a = at(index);
  if (offset == 0.0 || n < 2) return a;
  return interpolate(a, at(offset > 0 ? index + 1 : index - 1), std::min(1.0, std::abs(offset)));
}

Scene loadScene(const std::string& path) { return sceneFromJson(readJsonFile(path), path); }

Scene sceneFromJson(const nlohmann::json& json, const std::string& path) {
  JsonObjectReader r(json, path);
  const fs::path base = fs::path(path).parent_path();
  Scene s;
  s.source = path;
  s.field_path = resolve(base, r.string("field"));
  s.field = loadFieldSpec(s.field_path);
  readCamera(r, base, &s);
  const int seed = r.integer("seed", 1);
  if (seed < 0) r.fail("seed", "expected an integer >= 0");
  s.seed = static_cast<std::uint64_t>(seed);
  s.supersample = r.integer("supersample", s.supersample);
  if (s.supersample < 1 || s.supersample > 4)
    r.fail("supersample", "expected 1 .. 4 rays per pixel and axis");
  const std::string shading = r.string("floor_shading", "baked");
  if (shading != "analytic" && shading != "baked")
    r.fail("floor_shading", "expected \"analytic\" or \"baked\"");
  s.floor_shading = shading == "baked" ? FloorShading::kBaked : FloorShading::kAnalytic;
  const std::string faces = r.string("cube_faces", "fitted");
  if (faces != "square" && faces != "fitted")
    r.fail("cube_faces", "expected \"square\" or \"fitted\"");
  s.cube_faces = faces == "fitted" ? CubeFaces::kFitted : CubeFaces::kSquare;
  s.cube_face_px = r.integer("cube_face_px", 0);
  if (s.cube_face_px != 0 && (s.cube_face_px < 64 || s.cube_face_px > 4096)) {
    r.fail("cube_face_px", "expected 0 (automatic) or 64 .. 4096");
  }

  readCameraRobot(r, base, &s);
  readMotionSensors(r, path, &s);
  s.trajectory = applyKidnaps(std::move(s.trajectory), s.kidnaps);
  checkTrajectory(r, s);
  readRobots(r, base, path, &s);
  readObjects(r, base, path, &s);
  readAppearance(r, &s);
  r.finish();
  return s;
}

}  // namespace omnipitch

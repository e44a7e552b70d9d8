#include "omnipitch/sim/omni_renderer.hpp"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>

#include "cube_pass.hpp"
#include "gl.hpp"
#include "ground_truth.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/field/field_model.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/sim/gl_context.hpp"
#include "omnipitch/sim/mesh.hpp"
#include "sample_tables.hpp"
#include "sensor.hpp"
#include "warp_pass.hpp"

namespace omnipitch {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// A camera whose viewpoint sits inside its own robot's body (a calibration's height below
// the mast that holds the mirror) would see nothing but the body's inside: refused.
void checkViewpointAboveBody(const Scene& scene, const CameraModel& camera) {
  constexpr double kAxisM = 0.1;  // the part of the body that can hold the viewpoint
  if (scene.body_asset.empty()) return;
  const Eigen::Vector3d v = camera.viewpoint();
  double top = -1e9;
  for (const Vertex& p : loadGltfMesh(scene.body_asset).vertices) {
    if (std::hypot(p.position[0] - v.x(), p.position[1] - v.y()) <= kAxisM)
      top = std::max(top, static_cast<double>(p.position[2]));
  }
  if (top >= v.z()) {
    throw InputError(
        scene.source + ": the camera robot's body (" + scene.body_asset + ") reaches " +
        std::to_string(top) +
        " m near its axis, above the camera's "
        "viewpoint at " +
        std::to_string(v.z()) +
        " m: the camera would see its inside. Raise the viewpoint or use a lower body");
  }
}

}  // namespace

int cubeFaceSizeFor(const CameraModel& camera) {
  // Faces in steps of 64 texels (llvmpipe's tiles), at most 2048: the default mirror needs
  // 1920, and a face of 2048 is 16 MiB of color, id and depth each.
  constexpr double kStepPx = 64.0, kMaxPx = 2048.0;
  double n = 0.0;
  if (const auto* omni = dynamic_cast<const OmniCamera*>(&camera)) {
    n = std::ceil(2.0 * omni->gammaPx() / (omni->xi() * omni->xi()));
  } else {
    double finest = M_PI;
    const Eigen::Vector2d c = camera.center();
    for (double rho = 1.0; rho + 1.0 <= camera.seenRadiusPx(); rho += 1.0) {
      const std::optional<Ray> here = camera.backProject(c + Eigen::Vector2d(rho, 0.0));
      const std::optional<Ray> out = camera.backProject(c + Eigen::Vector2d(rho + 1.0, 0.0));
      const std::optional<Ray> across = camera.backProject(c + Eigen::Vector2d(rho, 1.0));
      if (!here) continue;
      for (const std::optional<Ray>& next : {out, across}) {
        if (next) {
          const double cosine = std::clamp(here->direction.dot(next->direction), -1.0, 1.0);
          finest = std::min(finest, std::max(1e-6, std::acos(cosine)));
        }
      }
    }
    n = std::ceil(2.0 / finest);
  }
  return static_cast<int>(std::min(kMaxPx, kStepPx * std::ceil(n / kStepPx)));
}

// The passes and what they share; omni_renderer.hpp says what a frame is.
struct OmniRenderer::Impl {
  GlContext context;  // first: current while the passes are made and destroyed
  Scene scene;
  std::shared_ptr<const CameraModel> camera_model;
  const CameraModel& camera;
  FieldModel field;
  int width, height, ss, face_px;
  std::array<std::array<int, 2>, 6> face_texels{};
  std::optional<CubePass> cube;
  std::optional<WarpPass> warp;
  cv::Mat gain;  // sensorGain(), computed once
  cv::Mat work_bgr_ss, work_bgr8, work_focus;
  RenderTiming timing;

  Impl(const Scene& s, std::optional<GlBackend> gl)
      : context(gl),
        scene(s),
        camera_model(sceneCamera(s)),
        camera(*camera_model),
        field(s.field),
        width(camera.width()),
        height(camera.height()),
        ss(s.supersample),
        face_px(s.cube_face_px > 0 ? s.cube_face_px : cubeFaceSizeFor(camera)) {
    checkViewpointAboveBody(scene, camera);
    const SampleTables tables(camera, ss, face_px, s.cube_faces == CubeFaces::kFitted);
    for (std::size_t f = 0; f < 6; ++f) {
      const FaceUse& use = tables.faces()[f];
      if (use.used) face_texels[f] = {use.width, use.height};
    }
    cube.emplace(scene, camera.viewpoint().z(), tables);
    warp.emplace(scene, field, tables);
    warp->bakeBody(*cube);
    gain = sensorGain(scene.sensor, camera);
    gl::check("renderer setup");
  }

  // The GL objects of the passes are deleted in this context, whichever was current before.
  ~Impl() {
    context.makeCurrent();
    warp.reset();
    cube.reset();
  }

  void drawStruts() {
    const MirrorStruts& st = scene.struts;
    if (st.azimuths_rad.empty()) return;
    cv::Mat color = warp->colorSamples();
    cv::Mat ids = warp->idSamples();
    // Image point x is sample (x + 0.5) ss - 0.5; 4 fractional bits for cv::line.
    constexpr int kShift = 4;
    const auto sample = [&](const Eigen::Vector2d& x) {
      const Eigen::Vector2d q = ((x.array() + 0.5) * ss - 0.5) * (1 << kShift);
      return cv::Point(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())));
    };
    const double beyond = std::hypot(width, height);  // past every border
    const int thickness = std::max(1, static_cast<int>(std::lround(st.width_px * ss)));
    const cv::Scalar rgba(255 * st.color.x(), 255 * st.color.y(), 255 * st.color.z(), 255);
    for (const double a : st.azimuths_rad) {
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      const cv::Point from = sample(camera.center() + st.from_px * dir),
                      to = sample(camera.center() + beyond * dir);
      cv::line(color, from, to, rgba, thickness, cv::LINE_8, kShift);
      cv::line(ids, from, to, cv::Scalar(0), thickness, cv::LINE_8, kShift);
    }
  }

  RenderedFrame finish(const Pose2& field_from_robot, int frame_index, bool keep_sample_ids) {
    drawStruts();
    RenderedFrame out;
    out.field_from_robot = field_from_robot;

    // Ground truth from the samples' surface ids: the line mask, the circle's visibility.
    const cv::Mat ids = warp->idSamples();
    out.line_mask =
        lineMask(ids, ss, surface_id::kFirstLine,
                 static_cast<std::uint16_t>(surface_id::kFirstLine + field.elements().size()));
    out.circle_visible = circleVisibility(out.line_mask, camera, field_from_robot,
                                          scene.field.center_circle_radius_m);
    if (keep_sample_ids) out.sample_ids = ids.clone();

    // Color: average the samples (in 8 bits, exact to rounding), then the sensor.
    // The work images are members: reusing them saves the page faults of fresh buffers
    // every frame, which cost more than the arithmetic.
    const cv::Mat rgba = warp->colorSamples();
    cv::cvtColor(rgba, work_bgr_ss, cv::COLOR_RGBA2BGR);
    if (ss > 1) cv::resize(work_bgr_ss, work_bgr8, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    const SensorEffects& sensor = scene.sensor;
    if (sensor.focus_blur_rim_px > 0) {
      applyFocusBlur(ss > 1 ? work_bgr8 : work_bgr_ss, sensor.focus_blur_rim_px, camera.center(),
                     camera.rimRadiusPx(), &work_focus);
    }
    applySensor(sensor.focus_blur_rim_px > 0 ? work_focus
                : ss > 1                     ? work_bgr8
                                             : work_bgr_ss,
                {gain, sensor.blur_sigma_px, sensor.noise_sigma / 255.0},
                scene.seed * 1000003ull + static_cast<std::uint64_t>(frame_index), &out.image);
    return out;
  }
};

OmniRenderer::OmniRenderer(const Scene& scene, std::optional<GlBackend> gl)
    : impl_(std::make_unique<Impl>(scene, gl)) {}
OmniRenderer::~OmniRenderer() = default;

namespace {

// An instant of a frame's exposure: the camera robot's pose then, and how many frames from
// the frame's own instant it lies (what the other robots' poses are interpolated by).
struct Instant {
  Pose2 pose;
  double frame_offset = 0;
};

// The instants a frame's exposure averages, the frame's own last; just it without an
// exposure or for a pose that is not the scene path's frame.
std::vector<Instant> exposureInstants(const Scene& scene, const CameraModel& camera,
                                      const Pose2& field_from_robot, int frame_index) {
  const SensorEffects& s = scene.sensor;
  const std::vector<Pose2>& path = scene.trajectory;
  const bool on_path = frame_index >= 0 && frame_index < static_cast<int>(path.size()) &&
                       path[static_cast<std::size_t>(frame_index)].t == field_from_robot.t &&
                       path[static_cast<std::size_t>(frame_index)].theta == field_from_robot.theta;
  if (!(s.exposure_s > 0) || !on_path || path.size() < 2) return {{field_from_robot, 0.0}};
  // The pose `dt` seconds from the frame's instant, along the path between this frame and
  // the next (or the one before), at the path's frame rate; beyond its ends, extrapolated.
  const std::size_t i = static_cast<std::size_t>(frame_index);
  const auto at = [&](double dt) {
    const double f = dt * scene.fps;
    const bool forward = (f >= 0 && i + 1 < path.size()) || i == 0;
    return interpolate(path[i], forward ? path[i + 1] : path[i - 1], forward ? f : -f);
  };
  int n = s.exposure_instants;
  if (n == 0) {
    // The image motion over the exposure: floor points 0.5 .. 8 m away, 16 azimuths, seen
    // from the poses at its start and end; one instant per pixel of the most any point
    // moves, of these and of the moving robots below.
    const Pose2 start = at(-s.exposure_s / 2), end = at(s.exposure_s / 2);
    double smear = 0;
    for (const double d : {0.5, 1.0, 2.0, 4.0, 8.0}) {
      for (int k = 0; k < 16; ++k) {
        const Eigen::Vector2d p = field_from_robot * (d * Eigen::Vector2d(std::cos(k * M_PI / 8),
                                                                          std::sin(k * M_PI / 8)));
        const auto a = camera.floorToPixel(start.inverse() * p),
                   b = camera.floorToPixel(end.inverse() * p);
        if (a && b) smear = std::max(smear, (*a - *b).norm());
      }
    }
    // And the moving robots': their floor points (the middle and four 0.25 m out, so a
    // robot that spins counts) from where each stands at the exposure's start, seen from
    // the camera then, to where it stands at its end, seen from the camera then.
    const double half = s.exposure_s / 2 * scene.fps;  // frames
    for (const PlacedAsset& robot : scene.robots) {
      if (robot.poses_per_frame.size() < 2) continue;
      const Pose2 from = poseAt(robot.poses_per_frame, frame_index, -half),
                  to = poseAt(robot.poses_per_frame, frame_index, half);
      for (int k = 0; k < 5; ++k) {
        const Eigen::Vector2d local =
            k == 0 ? Eigen::Vector2d::Zero()
                   : Eigen::Vector2d(0.25 * std::cos(k * M_PI / 2), 0.25 * std::sin(k * M_PI / 2));
        const auto a = camera.floorToPixel(start.inverse() * (from * local)),
                   b = camera.floorToPixel(end.inverse() * (to * local));
        if (a && b) smear = std::max(smear, (*a - *b).norm());
      }
    }
    n = std::min(kMaxExposureInstants, 1 + static_cast<int>(std::ceil(smear)));
  }
  static_assert(kMaxExposureInstants % 2 == 1, "an odd count fits under the bound");
  n += n % 2 == 0 ? 1 : 0;  // odd: the middle instant is the frame's own
  std::vector<Instant> instants;
  for (int k = 0; k < n; ++k) {
    if (k == n / 2) continue;
    const double dt = s.exposure_s * (static_cast<double>(k) / (n - 1) - 0.5);
    instants.push_back({at(dt), dt * scene.fps});
  }
  instants.push_back({field_from_robot, 0.0});  // last: its ids are the truth's
  return instants;
}

}  // namespace

RenderedFrame OmniRenderer::render(const Pose2& field_from_robot, int frame_index,
                                   bool keep_sample_ids) {
  Impl& r = *impl_;
  r.context.makeCurrent();
  r.timing = RenderTiming{};
  const std::vector<Instant> instants =
      exposureInstants(r.scene, r.camera, field_from_robot, frame_index);
  cv::Mat sum;
  for (const auto& [pose, frame_offset] : instants) {
    auto t0 = Clock::now();
    r.cube->draw(pose, frame_index, false, frame_offset);
    glFinish();
    r.timing.cube_ms += msSince(t0);
    t0 = Clock::now();
    r.warp->draw(pose, *r.cube);
    glFinish();
    r.timing.warp_ms += msSince(t0);
    t0 = Clock::now();
    r.warp->readBack();
    r.timing.readback_ms += msSince(t0);
    if (instants.size() > 1) {
      if (sum.empty()) sum = cv::Mat::zeros(r.warp->colorSamples().size(), CV_32FC4);
      cv::accumulate(r.warp->colorSamples(), sum);
    }
  }
  // The exposure's mean color into the pass's samples (the struts and the sensor follow).
  if (instants.size() > 1) {
    cv::Mat color = r.warp->colorSamples();
    sum.convertTo(color, CV_8UC4, 1.0 / static_cast<double>(instants.size()));
  }
  r.timing.instants = static_cast<int>(instants.size());
  auto t0 = Clock::now();
  RenderedFrame frame = r.finish(field_from_robot, frame_index, keep_sample_ids);
  r.timing.post_ms = msSince(t0);
  return frame;
}

const RenderTiming& OmniRenderer::lastTiming() const { return impl_->timing; }
int OmniRenderer::cubeFacePx() const { return impl_->face_px; }

std::array<std::array<int, 2>, 6> OmniRenderer::cubeFaceTexels() const {
  return impl_->face_texels;
}
std::string OmniRenderer::glDescription() const { return impl_->context.description(); }
GlBackend OmniRenderer::glBackend() const { return impl_->context.backend(); }

}  // namespace omnipitch

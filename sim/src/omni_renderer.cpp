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
    throw InputError(scene.source + ": the camera robot's body (" + scene.body_asset +
                     ") reaches " + std::to_string(top) + " m near its axis, above the camera's "
                     "viewpoint at " + std::to_string(v.z()) +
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
  std::uint16_t circle_id = 0;
  std::optional<CubePass> cube;
  std::optional<WarpPass> warp;
  cv::Mat gain;  // sensorGain(), computed once
  cv::Mat work_bgr_ss, work_bgr8;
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
    for (const LineElement& e : field.elements()) {
      if (e.kind == LineKind::kCenterCircle) {
        circle_id =
            static_cast<std::uint16_t>(surface_id::kFirstLine + (&e - field.elements().data()));
      }
    }
    checkViewpointAboveBody(scene, camera);
    const SampleTables tables(camera, ss, face_px);
    cube.emplace(scene, camera.viewpoint().z(), face_px, tables.faces());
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
    out.circle_visible = circleVisibility(ids, ss, camera, field_from_robot,
                                          scene.field.center_circle_radius_m, circle_id);
    if (keep_sample_ids) out.sample_ids = ids.clone();

    // Color: average the samples (in 8 bits, exact to rounding), then the sensor.
    // The work images are members: reusing them saves the page faults of fresh buffers
    // every frame, which cost more than the arithmetic.
    const cv::Mat rgba = warp->colorSamples();
    cv::cvtColor(rgba, work_bgr_ss, cv::COLOR_RGBA2BGR);
    if (ss > 1) cv::resize(work_bgr_ss, work_bgr8, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    const SensorEffects& sensor = scene.sensor;
    applySensor(ss > 1 ? work_bgr8 : work_bgr_ss,
                {gain, sensor.blur_sigma_px, sensor.noise_sigma / 255.0},
                scene.seed * 1000003ull + static_cast<std::uint64_t>(frame_index), &out.image);
    return out;
  }
};

OmniRenderer::OmniRenderer(const Scene& scene, std::optional<GlBackend> gl)
    : impl_(std::make_unique<Impl>(scene, gl)) {}
OmniRenderer::~OmniRenderer() = default;

RenderedFrame OmniRenderer::render(const Pose2& field_from_robot, int frame_index,
                                   bool keep_sample_ids) {
  Impl& r = *impl_;
  r.context.makeCurrent();
  auto t0 = Clock::now();
  r.cube->draw(field_from_robot, frame_index);
  glFinish();
  r.timing.cube_ms = msSince(t0);
  t0 = Clock::now();
  r.warp->draw(field_from_robot, *r.cube);
  glFinish();
  r.timing.warp_ms = msSince(t0);
  t0 = Clock::now();
  r.warp->readBack();
  r.timing.readback_ms = msSince(t0);
  t0 = Clock::now();
  RenderedFrame frame = r.finish(field_from_robot, frame_index, keep_sample_ids);
  r.timing.post_ms = msSince(t0);
  return frame;
}

const RenderTiming& OmniRenderer::lastTiming() const { return impl_->timing; }
int OmniRenderer::cubeFacePx() const { return impl_->face_px; }
std::string OmniRenderer::glDescription() const { return impl_->context.description(); }
GlBackend OmniRenderer::glBackend() const { return impl_->context.backend(); }

}  // namespace omnipitch

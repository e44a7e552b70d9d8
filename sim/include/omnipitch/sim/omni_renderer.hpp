#pragma once
// Renders a scene as the omnidirectional camera sees it, with exact ground truth.
//
// Per output sample (`supersample`^2 per pixel) the mirror model gives, once, the ray
// and, where the ray goes down, its exact floor point in the robot frame
// (`CameraModel::backProject`: the hyperbolic mirror in closed form or by exact
// reflection, any mirror of revolution by exact reflection, or a team's calibration).
// 1. Objects (robots, goals, ball, clutter) are drawn into a cube at the mirror's
//    viewpoint: color, surface id, depth. Only the cube faces and face areas the rays use
//    are drawn; each face has as many texels along each axis as its samples need
//    (scene.cube_faces fitted, the default: the side faces' rows in elevation, finer than
//    their columns in azimuth), or all are square (square). The camera robot's own
//    body does not move in the robot frame: it is drawn once and baked, with each sample's floor
//    point, into one per-sample table. The depth is cleared once every 8 frames; each frame draws
//    into its own slice of the depth range, nearer than the earlier ones', so that what they left
//    neither hides nor counts (the distance read back is exact in every slice).
// 2. A warp pass shades each sample. Where the floor is nearer than any object along the
//    ray, the floor point is moved into the field frame by the pose and the paint's
//    coverage over the sample's footprint on the floor is evaluated there, from the
//    paint's distance: read from a table baked once per scene (scene.floor_shading baked,
//    the default) or of every nearby line element (analytic, the exact reference). Lines
//    are anti-aliased at any distance, and a sample shows a line when paint reaches into
//    its cell. Otherwise the sample shows the object (or the own body).
//    With a non-ideal mounting the floor is still exact; objects are sampled from the
//    viewpoint's cube, a parallax of at most the rays' distance from the viewpoint
//    (sub-millimetre for the mountings a what-if study sweeps; for a mirror that is not
//    central, CameraModel::viewpointSpreadM() says it). Only a polygon around the
//    mirror's disk is shaded; the samples outside it keep the color they were cleared to.
// 3. Samples are averaged into pixels; the line mask marks a pixel when any of its
//    samples shows a line.
// The ray tables and the read-back buffers are both in OpenCV row order, so the GL's
// bottom-up row numbering never reaches an image: that is the one flip.
//
// Sensor effects (exposure, vignetting, blur, noise) follow on the CPU with OpenCV and a
// counter-based Gaussian generator (sensor.hpp), seeded by the scene's seed and the
// frame index: the same scene, seed and frame give the same bytes, whatever was rendered
// before.
//
// Departure from DESIGN.md, which draws the floor into the cubemap too: a cubemap texel
// at the rim spans a pixel, so far lines thinner than a texel vanished from it and the
// mask had to be patched; mipmapping the 1920-px faces cost more than drawing them. The
// analytic floor is exact, anti-aliased, and 3x faster (render_bench).

#include <opencv2/core.hpp>

#include <array>
#include <memory>
#include <optional>

#include "omnipitch/field/pose2.hpp"
#include "omnipitch/sim/gl_context.hpp"
#include "omnipitch/sim/scene.hpp"

namespace omnipitch {

struct RenderedFrame {
  cv::Mat image;          // CV_8UC3, BGR, width x height of the mirror spec
  cv::Mat line_mask;      // CV_8U, 255 where a field line is seen (after occlusion)
  double circle_visible;  // fraction of the center circle's centerline seen, [0, 1]
  Pose2 field_from_robot;
  cv::Mat sample_ids;  // CV_16U, the surface id (mesh.hpp) of every sample:
                       // supersample x height rows, supersample x width columns
};

/// Milliseconds spent in each part of the last render().
struct RenderTiming {
  double cube_ms = 0;
  double warp_ms = 0;
  double readback_ms = 0;
  double post_ms = 0;
  int instants = 1;  // renderings averaged (SensorEffects::exposure_s)
};

class OmniRenderer {
 public:
  /// Creates its own GL context of `gl` (without one, GlContext's default: OMNIPITCH_GL,
  /// else OSMesa, else EGL); throws InputError (no context, shader errors) or
  /// SpecError (an asset that does not load).
  explicit OmniRenderer(const Scene& scene, std::optional<GlBackend> gl = std::nullopt);
  ~OmniRenderer();
  OmniRenderer(const OmniRenderer&) = delete;
  OmniRenderer& operator=(const OmniRenderer&) = delete;

  /// One frame with the camera robot at `field_from_robot`; `frame_index` seeds the noise
  /// and places the moving robots (their pose of that frame, modulo their count).
  RenderedFrame render(const Pose2& field_from_robot, int frame_index,
                       bool keep_sample_ids = false);

  const RenderTiming& lastTiming() const;
  /// The cube's faces at most (scene.cube_face_px, else cubeFaceSizeFor), texels a side.
  int cubeFacePx() const;
  /// Each face's texels, columns by rows, in the order +X, -X, +Y, -Y, +Z, -Z of the robot
  /// frame (the side faces' rows in elevation); 0 x 0 for a face no sample sees.
  std::array<std::array<int, 2>, 6> cubeFaceTexels() const;
  /// The GL implementation in use, for logs.
  std::string glDescription() const;
  GlBackend glBackend() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Cube face size that keeps the mirror's rim from being undersampled: a face texel must
/// not span more than one output pixel. For the hyperbolic mirror, radially at the rim,
/// N >= 2 gamma / xi^2; for any other camera, N >= 2 / (the smallest angle between the
/// rays of neighbouring pixels along the image's +u axis, radially or across). Rounded
/// up to a multiple of 64 and capped at 2048. (Only objects are drawn into the cube.)
int cubeFaceSizeFor(const CameraModel& camera);

}  // namespace omnipitch

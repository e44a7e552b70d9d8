#pragma once
// Renders a scene as the omnidirectional camera sees it, with exact ground truth.
//
// 1. A cubemap at the mirror's viewpoint (robot frame): the floor (carpet, then the
//    painted lines) is drawn flat without depth, since nothing lies below it; robots,
//    goals, the ball, clutter and the camera robot's own body are drawn over it with the
//    depth test. A second color attachment holds a surface id per texel.
// 2. A warp pass looks up each output sample's ray in a table computed once from the
//    mirror model (OmniCamera::backProject: closed form or exact reflection), samples the
//    cubemap (mipmapped color, nearest id) and writes color and id.
//    With a non-ideal mounting the rays do not meet in one point; sampling them from the
//    viewpoint's cubemap leaves a parallax of at most the rays' distance from the
//    viewpoint (sub-millimetre for the mountings a what-if study sweeps).
// 3. `supersample`^2 samples per pixel are averaged (anti-aliasing); the line mask marks
//    a pixel when any of its samples shows a field line.
// The ray table and the read-back buffers are both in OpenCV row order, so the GL's
// bottom-up row numbering never reaches an image: that is the one flip.
//
// Sensor effects (exposure, vignetting, blur, noise) follow on the CPU with OpenCV,
// seeded by the scene's seed and the frame index: the same scene, seed and frame give
// the same bytes.

#include <opencv2/core.hpp>

#include <memory>

#include "omnipitch/field/pose2.hpp"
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
};

class OmniRenderer {
 public:
  /// Creates its own GL context; throws std::runtime_error (no OSMesa, shader errors) or
  /// SpecError (an asset that does not load).
  explicit OmniRenderer(const Scene& scene);
  ~OmniRenderer();
  OmniRenderer(const OmniRenderer&) = delete;
  OmniRenderer& operator=(const OmniRenderer&) = delete;

  /// One frame with the camera robot at `field_from_robot`; `frame_index` seeds the noise.
  RenderedFrame render(const Pose2& field_from_robot, int frame_index,
                       bool keep_sample_ids = false);

  const RenderTiming& lastTiming() const;
  int cubeFacePx() const;
  /// The GL implementation in use, for logs.
  std::string glDescription() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Cube face size that keeps the mirror's rim from being undersampled: a face texel must
/// not span more than one output pixel radially at the rim, N >= 2 gamma / xi^2, rounded
/// up to a multiple of 64 and capped at 2048.
int cubeFaceSizeFor(double xi, double gamma_px);

}  // namespace omnipitch

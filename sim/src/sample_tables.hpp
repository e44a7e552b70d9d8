#pragma once
// Private to the renderer: what it works out once per scene on the CPU, before any GL
// call, as plain data that the tests check without a GL context.
//
// The image is sampled `ss` x `ss` times a pixel. For every sample (rows in OpenCV order,
// the sample's center at ((i + 0.5) / ss - 0.5, (j + 0.5) / ss - 0.5) in pixels) the
// camera model's exact ray (CameraModel::backProject: mounting errors, mirrors that are
// not central, calibrations) gives
//   - the ray table: its direction in the robot frame (w = 1 where the mirror is seen),
//   - the floor table: where the ray meets the floor (x, y in the robot frame), its
//     distance from the viewpoint, and its footprint: the largest step to a neighbouring
//     sample that also sees the floor (what the floor's shading filters over);
// and over all samples the rectangle of each cube face the warp reads (the cube pass
// draws only those), and the disk of samples that see the mirror (the warp's extent).

#include <Eigen/Core>

#include <array>
#include <vector>

#include "omnipitch/mirror/camera_model.hpp"

namespace omnipitch {

/// The renderer's cube: six faces, each a layer of 2D array textures (CubePass), in the
/// order +X, -X, +Y, -Y, +Z, -Z of the robot frame. A face looks along `axis`; its texel
/// columns run along `right` (axis x up) and its rows along `up`. Square faces take the
/// cube map's orientation (OpenGL 4.5, table 8.19: the same texels as a cube map's
/// look-up); fitted ones turn the side faces' robot z up, so that their rows run in
/// elevation, which the rim of an omni image needs far finer than azimuth.
struct CubeFaceAxes {
  Eigen::Vector3f axis, right, up;
};
const std::array<CubeFaceAxes, 6>& cubeFaceAxes(bool fitted);

/// Which face a direction falls on (its largest component; of a tie, the later axis) and
/// where on it, in [0, 1]^2: s along the face's right, t along its up.
int cubeFace(const Eigen::Vector3f& d, bool fitted, float* s, float* t);

/// The rectangle of a cube face the warp samples, in texels, and whether at all; the
/// face's size, texel columns by rows, as fine as its samples need (SampleTables).
struct FaceUse {
  bool used = false;
  int width = 0, height = 0;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

class SampleTables {
 public:
  /// Linear filtering and the faces' seams reach this far past the sampled area.
  static constexpr int kMarginTexels = 4;

  /// `supersample` samples a pixel along each axis; square faces of `face_px` texels, or
  /// `fitted` ones: each face's columns and rows as many as give every sample on it at
  /// least one texel along each (the smallest step between neighbouring samples there), in
  /// steps of 64 (llvmpipe's tiles), at most `face_px`. The side faces of an omni image
  /// then need their rows for the rim's elevation and their columns for its azimuth, about
  /// twice the rim's radius in samples.
  SampleTables(const CameraModel& camera, int supersample, int face_px, bool fitted = false);

  int width() const { return width_; }    // samples
  int height() const { return height_; }  // samples
  /// RGBA per sample: the ray's direction and 1, or 0 where the mirror is not seen.
  const std::vector<float>& rays() const { return rays_; }
  /// RGBA per sample: floor x, y (metres, robot frame), distance from the viewpoint
  /// (metres) and footprint (metres); all 0 where the ray does not meet the floor.
  const std::vector<float>& floor() const { return floor_; }
  const std::array<FaceUse, 6>& faces() const { return faces_; }
  const std::array<CubeFaceAxes, 6>& faceAxes() const { return cubeFaceAxes(fitted_); }
  /// The cube's layers: the largest face's columns and rows.
  int layerWidth() const { return layer_width_; }
  int layerHeight() const { return layer_height_; }
  /// The disk, in sample coordinates, that holds every sample that sees the mirror.
  const Eigen::Vector2d& diskCenter() const { return disk_center_; }
  double diskRadius() const { return disk_radius_; }

 private:
  int width_, height_;
  bool fitted_;
  std::vector<float> rays_, floor_;
  std::array<FaceUse, 6> faces_{};
  int layer_width_ = 0, layer_height_ = 0;
  Eigen::Vector2d disk_center_ = Eigen::Vector2d::Zero();
  double disk_radius_ = 0.0;
};

}  // namespace omnipitch

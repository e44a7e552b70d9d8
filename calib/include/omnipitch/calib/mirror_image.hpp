#pragma once
// The mirror's image found in recorded frames alone, with no calibration: the circle
// inside which the image changes from frame to frame (the mirror shows the field around a
// robot that moves), outside which it does not (the mirror's holder, the dark surround).
// Its center is where a radial calibration's center starts (the mirror's axis, which lies
// beside it where the mirror sits off the optical axis: 2.3 px on the lab's frames); its
// radius is the rim, the search's outer bound.
//
//   live(p)  = range over the frames of the grey value at p (max - min), median-filtered
//              over 5 x 5 pixels, above Otsu's threshold of the ranges under Otsu's
//              threshold of all of them (the static apart from the weakly moving)
//   rim(ray) = scanning a ray inward from the image border, the first radius at which
//              kRunPx samples in a row are mostly live (the mirror's content begins)
//   circle   = argmin over (c, R) of sum rho(|rim_i - c| - R), rho a Cauchy loss of scale
//              loss_px (Ceres), so that rays along a strut or past a static object at the
//              rim do not pull it; the points more than 3 scales inside it dropped (a
//              ray's rim point is never beyond the rim, but short of it where a wall
//              looks alike from every pose) and the circle fitted again; the rays are
//              cast again from the fitted center.
//
// The body and struts in the middle of the image are static too, but a ray scanned inward
// meets the mirror's moving content before them.

#include <opencv2/core.hpp>

#include <Eigen/Core>

#include <vector>

namespace omnipitch {

struct MirrorImageOptions {
  int rays = 360;        // rays cast, evenly spread in angle
  double loss_px = 2.0;  // the circle fit's Cauchy scale
  int passes = 3;        // rays cast from the image center, then from each fitted center

  /// Throws InputError naming the option and the value.
  void check() const;
};

struct MirrorImage {
  Eigen::Vector2d center_px{0, 0};
  double rim_radius_px = 0;
  int rays = 0;               // rays cast in the last pass
  int rays_on_rim = 0;        // those whose rim point lies within 3 loss scales of the circle
  double rms_px = 0;          // the rim points on the rim about the circle
  double live_threshold = 0;  // grey levels of range above which a pixel is live
};

/// The mirror's image in `frames` (8-bit, grey or BGR, one size; at least two, taken at
/// different poses). Throws InputError for fewer than two frames, frames of another size
/// or type, or frames in which fewer than a quarter of the rays find a rim (nothing moves
/// between them, or the mirror fills the whole image).
MirrorImage findMirrorImage(const std::vector<cv::Mat>& frames,
                            const MirrorImageOptions& options = {});

}  // namespace omnipitch

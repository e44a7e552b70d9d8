#pragma once
// Where the localizer searches a frame: the calibration's annulus, the calibration's own
// mask, a mask PNG given beside it, and masks derived from recorded frames (the static
// pixels of the robot's body and the mirror's struts).

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

/// A search mask PNG (0: never searched) for `size` frames, as grey; throws
/// InputError naming the file when it cannot be read or its size differs.
cv::Mat readMaskPng(const std::string& path, cv::Size size);

/// The mask a localizer with `calibration` searches `size` frames through: searchMask's
/// annulus, and-ed with the calibration's own mask if it has one and with the PNG at
/// `extra_mask_path` if that is not empty. No `body_radius_m`: kDefaultBodyRadiusM, or,
/// when the calibration carries its own mask (which holds the robot's body), none.
cv::Mat calibrationSearchMask(const RadialCalibration& calibration, cv::Size size, double rim_px,
                              std::optional<double> body_radius_m,
                              const std::string& extra_mask_path);

/// The static pixels of recorded frames, to leave out of the search: those dark in every
/// frame (a black body, black struts), with `static_edges` and three frames or more also
/// the localizer's Canny edges found in every frame within a pixel (the outline of a body
/// or a strut that is not dark, on a floor of any brightness: the field's lines move
/// between frames of a moving robot, these do not), and those beyond `radius_px` from
/// `center_px`; all grown by `grow_px`. 0 there, 255 elsewhere.
struct StaticMask {
  cv::Mat mask;
  int dark_px = 0;          // hidden as dark in every frame (before growing)
  int edge_px = 0;          // hidden as an edge in every frame (before growing), not dark
  bool edges_used = false;  // the edge rule ran (static_edges and >= 3 frames)
};
StaticMask staticMask(const std::vector<cv::Mat>& frames, const Eigen::Vector2d& center_px,
                      double radius_px, int dark_below, int grow_px, bool static_edges = true);

}  // namespace omnipitch

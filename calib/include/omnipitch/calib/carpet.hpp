#pragma once
// A calibration carpet seen by the camera: concentric bright rings at known floor
// distances, found along rays from the mirror center.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "omnipitch/calib/center_fit.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

/// The rings of a calibration carpet (concentric bright rings at known floor distances
/// `rings_m`, increasing) seen in a grey image around `center_px`: the brightness profile
/// along 720 rays from the center, the median over the rays at each radius (struts and
/// spokes cross few rays at any one radius, a ring all of them), its peaks in order of
/// radius matched to the rings in order, each peak's radius refined to a sub-pixel by a
/// parabola. Throws SpecError (naming `source`) when fewer peaks than rings stand out.
std::vector<RadialSample> ringsFromCarpet(const cv::Mat& grey, const Eigen::Vector2d& center_px,
                                          const std::vector<double>& rings_m,
                                          const std::string& source);

/// Each ring of ringsFromCarpet traced along the 720 rays: on every ray, the brightest
/// point within a few pixels of the ring's radius (at most 4 px, under half the gap to the
/// neighbouring rings), kept where it stands 8 grey levels above both ends of that window
/// (a strut or a spoke across the ray leaves no such peak), refined by a parabola. The
/// points of a ring lie on a circle about the true center, not about `center_px` if that
/// is off: fitRadialCalibrationAndCenter on them finds it.
std::vector<PixelSample> ringPointsFromCarpet(const cv::Mat& grey, const Eigen::Vector2d& center_px,
                                              const std::vector<double>& rings_m,
                                              const std::string& source);

}  // namespace omnipitch

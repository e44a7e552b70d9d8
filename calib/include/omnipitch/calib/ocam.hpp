#pragma once
// OCamCalib (Scaramuzza's toolbox) calibrations turned into samples of the radial
// calibration.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

/// An OCamCalib calibration (Scaramuzza's toolbox, `calib_results.txt`): the direct
/// polynomial, the center (row, column), the affine terms c, d, e and the image size.
struct OcamModel {
  std::vector<double> pol;  // a0, a1, ...: z(rho) of the ray (x, y, z) through a pixel
  double xc = 0, yc = 0;    // center: row, column (0-based)
  double c = 1, d = 0, e = 0;
  int height = 0, width = 0;

  /// The ray through image pixel (u = column, v = row), in the toolbox's sensor frame.
  Eigen::Vector3d ray(const Eigen::Vector2d& pixel) const;
  /// The center as an image pixel (u = column, v = row); the toolbox writes it (row, column).
  Eigen::Vector2d centerPx() const { return {yc, xc}; }
};

/// Reads calib_results.txt; throws SpecError naming the file and what is missing.
OcamModel readOcamModel(const std::string& path);

/// Samples for the radial calibration: along 16 azimuths from the center, the floor
/// distance of each pixel radius whose ray points at the floor (z < 0: the toolbox's z
/// runs along the optical axis towards the mirror, a0 < 0), for a viewpoint `height_m`
/// above the floor, out to `max_distance_m`.
std::vector<RadialSample> ocamRadialSamples(const OcamModel& model, double height_m,
                                            double max_distance_m);

/// The radial calibration of `model` about its center: the polynomial of `degree` fitted
/// to ocamRadialSamples. Throws InputError as those two do.
CalibrationFit ocamCalibration(const OcamModel& model, double height_m,
                               int degree = kDefaultCalibrationDegree,
                               double max_distance_m = kDefaultCalibrationDistanceM);

}  // namespace omnipitch

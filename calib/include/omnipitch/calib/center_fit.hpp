#pragma once
// The mirror center fitted with the radial polynomial, from samples that keep their pixel
// (a per-pixel distance table, a carpet's rings traced ray by ray).
//
// Unknowns: the center (u, v) and the coefficients c_k of D(rho) (radial_calibration.hpp).
// Residual of sample i at pixel p_i with floor distance d_i:
//
//   r_i = D(|p_i - center|) - d_i,
//
// minimized under Tukey's biweight loss (4.685 robust sigmas, sigma = 1.4826 * median |r|,
// at least 1 mm) so that stray samples (a misread ring, a table's odd pixel) do not pull
// the center: in rounds, each of which takes the loss's scale from the residuals so far and
// solves at it (Ceres Solver), until a round
// moves the center by under 1e-4 px. Where a mirror's axis misses the
// image's nominal center (a tilted mirror, an offset camera, a principal point off the
// sensor's middle) its floor rings are concentric about this center, not that one.

#include <Eigen/Core>

#include <vector>

#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

/// A floor distance seen at an image pixel: what a per-pixel distance table or a
/// carpet ring's point along one ray gives, before a center turns it into a radius.
struct PixelSample {
  Eigen::Vector2d pixel_px;
  double distance_m;
};

/// The samples' radii from `center_px`.
std::vector<RadialSample> radialSamples(const std::vector<PixelSample>& samples,
                                        const Eigen::Vector2d& center_px);

/// How the center fit ended.
struct CenterFit {
  CalibrationFit fit;              // fitRadialCalibration at the fitted center, over `kept`
  int iterations = 0;              // rounds (a scale, then a solve at it) taken
  bool converged = false;          // the last round moved the center by under 1e-4 px
  double last_step_px = 0;         // how far the last round moved it
  std::size_t dropped = 0;         // samples beyond 4.685 sigmas at the end (weight 0)
  Eigen::Vector2d shift_px{0, 0};  // fitted center minus the guess
};

/// Throws InputError as fitRadialCalibration does, or when the center moves
/// more than `max_shift_px` from the guess (the samples do not fix it).
CenterFit fitRadialCalibrationAndCenter(const std::vector<PixelSample>& samples, int degree,
                                        const Eigen::Vector2d& center_guess_px,
                                        double max_shift_px = 30.0);

}  // namespace omnipitch

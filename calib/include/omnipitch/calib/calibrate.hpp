#pragma once
// The radial calibration fitted to what a team has: (radius, distance) samples, a
// per-pixel floor distance table, or an image of a calibration carpet; optionally with the
// mirror center. One call, one report: what was read, what was dropped, where the center
// went, how well the polynomial fits, and over which radii the result holds.
//
//   samples CSV ----------------------------.
//   distance table --(pixels)--[center fit]--+--> robust refits --> reach cut --> calibration
//   carpet image --(rings traced)--[center fit, 3 passes]--'  (not for a carpet: exact samples)

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

enum class CalibrationSource {
  kSamples,  // a CSV `radius_px,distance_m`
  kTable,    // a per-pixel floor distance table (distance_table.hpp)
  kCarpet,   // a grey image of concentric rings at known distances (carpet.hpp)
};

struct CalibrationFitOptions {
  CalibrationSource source = CalibrationSource::kSamples;
  std::string path;                 // the file of that source
  std::vector<double> rings_m;      // carpet: the rings' floor distances, metres, increasing
  Eigen::Vector2d center_px{0, 0};  // the mirror center in the image (the guess with fit_center)
  bool fit_center = false;          // fit the center with the polynomial (table or carpet only)
  // Image pixel of the table's first number or of the carpet image's corner; none: the
  // table or image is a crop centered on center_px.
  std::optional<Eigen::Vector2d> origin_px;
  double table_unit_m = 0.001;  // the table's unit in metres (its numbers are millimetres)
  int degree = kDefaultCalibrationDegree;  // polynomial degree, 1 .. 20 (the paper's 8)
  double max_distance_m =
      kDefaultCalibrationDistanceM;  // samples farther than this are not fitted, metres
  // Refits that drop samples more than 3 robust sigmas (and 5 cm) off: tables hold stray
  // values. Not for a carpet, whose handful of samples has none to spare.
  int robust_passes = 3;
  std::string mask_path;  // a search mask PNG the calibration carries; empty: none
  // The frames' size (width, height, pixels) the calibration is for; none: not said.
  std::optional<Eigen::Vector2i> image_size_px;

  /// Throws InputError naming the field and the value.
  void check() const;
};

struct DistanceBandResidual {
  double from_m = 0, to_m = 0;  // floor distance band
  double max_abs_m = 0;         // the largest |fitted - sampled| of the samples in it
};

struct CalibrationReport {
  CalibrationFit fit;  // the calibration (reach, mask), the samples kept, their residuals
  Eigen::Vector2d given_center_px{0, 0};
  Eigen::Vector2d center_px{0, 0};  // fitted (fit_center) or given
  bool center_fitted = false;
  bool converged = true;            // the center fit's last step was under 1e-4 px (true without)
  int center_iterations = 0;        // Gauss-Newton steps of the last center fit (at most 30)
  double center_last_step_px = 0;   // how far its last step moved the center
  std::size_t samples_read = 0;     // within max_distance_m, before the robust refits
  std::size_t samples_dropped = 0;  // by the robust refits
  std::vector<RadialSample> rings;  // carpet: the rings found (radius, distance)
  // The fitted distance stopped growing before the samples' reach: the calibration holds
  // to `truncated_at_px` (the samples reached `samples_reach_px`).
  std::optional<double> truncated_at_px;
  double samples_reach_px = 0;
  std::vector<DistanceBandResidual> residual_by_distance;  // bands with samples only
};

/// Throws InputError for bad options, SpecError or InputError naming
/// the file for bad data, InputError when the fit does not grow with the radius.
CalibrationReport fitCalibration(const CalibrationFitOptions& options);

/// Two calibrations' floor distances radius by radius over the radii both hold.
struct CalibrationComparison {
  Eigen::Vector2d shift_px{0, 0};  // b's center minus a's
  double from_px = 0, to_px = 0;   // the radii both hold
  struct Row {
    double radius_px, a_m, b_m;
  };
  std::vector<Row> rows;  // every `step_px` and at to_px, where calibrations part most
  Row largest{0, 0, 0};   // the row with the largest |b - a|
};

/// Throws InputError unless step_px > 0, InputError when the radius
/// ranges do not overlap.
CalibrationComparison compareCalibrations(const RadialCalibration& a, const RadialCalibration& b,
                                          double step_px);

}  // namespace omnipitch

#pragma once
// Calibration samples from what teams really have: (pixel radius, floor distance) pairs in
// a CSV, or a per-pixel floor distance table (rows of numbers, `inf` where the pixel sees
// no floor), and static-pixel masks derived from recorded frames.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

/// A CSV with header `radius_px,distance_m`; throws SpecError naming the file and line.
std::vector<RadialSample> readRadialSamplesCsv(const std::string& path);

/// A per-pixel distance table: lines of numbers (`inf` or `nan` where there is no floor), in
/// `unit_m` metres (0.001 for millimetres), its pixel (0, 0) at `origin_px` of the image (none: the
/// table is centered on `center_px`, its entry (cols / 2, rows / 2) there, as a crop around
/// the mirror center is); samples of
/// the pixels with a finite distance up to `max_distance_m`, radii from `center_px`
/// (image pixels). Throws SpecError naming the file, line and column.
std::vector<RadialSample> readDistanceTable(const std::string& path,
                                            std::optional<Eigen::Vector2d> origin_px,
                                            const Eigen::Vector2d& center_px, double unit_m,
                                            double max_distance_m);

/// readDistanceTable with each sample's pixel kept, for fitting the center.
std::vector<PixelSample> readDistanceTablePixels(const std::string& path,
                                                 std::optional<Eigen::Vector2d> origin_px,
                                                 const Eigen::Vector2d& center_px, double unit_m,
                                                 double max_distance_m);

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

/// An OCamCalib calibration (Scaramuzza's toolbox, `calib_results.txt`): the direct
/// polynomial, the center (row, column), the affine terms c, d, e and the image size.
struct OcamModel {
  std::vector<double> pol;  // a0, a1, ...: z(rho) of the ray (x, y, z) through a pixel
  double xc = 0, yc = 0;    // center: row, column (0-based)
  double c = 1, d = 0, e = 0;
  int height = 0, width = 0;

  /// The ray through image pixel (u = column, v = row), in the toolbox's sensor frame.
  Eigen::Vector3d ray(const Eigen::Vector2d& pixel) const;
};

/// Reads calib_results.txt; throws SpecError naming the file and what is missing.
OcamModel readOcamModel(const std::string& path);

/// Samples for the radial calibration: along 16 azimuths from the center, the floor
/// distance of each pixel radius whose ray points at the floor (z < 0: the toolbox's z
/// runs along the optical axis towards the mirror, a0 < 0), for a viewpoint `height_m`
/// above the floor, out to `max_distance_m`.
std::vector<RadialSample> ocamRadialSamples(const OcamModel& model, double height_m,
                                            double max_distance_m);

/// A search mask PNG (0: never searched) for `size` frames, as grey; throws
/// std::runtime_error naming the file when it cannot be read or its size differs.
cv::Mat readMaskPng(const std::string& path, cv::Size size);

/// The mask a localizer with `calibration` searches `size` frames through: searchMask's
/// annulus, and-ed with the calibration's own mask if it has one and with the PNG at
/// `extra_mask_path` if that is not empty.
cv::Mat calibrationSearchMask(const RadialCalibration& calibration, cv::Size size, double rim_px,
                              double inner_px, const std::string& extra_mask_path);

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

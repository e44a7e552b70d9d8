#pragma once
// Calibration samples from what teams record: (pixel radius, floor distance) pairs in a
// CSV, or a per-pixel floor distance table (rows of numbers, `inf` where the pixel sees no
// floor).

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "omnipitch/calib/center_fit.hpp"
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

}  // namespace omnipitch

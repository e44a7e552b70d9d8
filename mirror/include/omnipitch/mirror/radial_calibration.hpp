#pragma once
// The radial polynomial calibration of the reference paper (Nakaguro, Sec. III-C): the
// floor distance seen at a pixel depends only on the pixel's distance rho from the image
// center, and a polynomial of degree n (8 in the paper) fitted by least squares maps one
// to the other:
//
//   D(rho) = sum_k c_k (rho / rho_max)^k,   rho in [0, rho_max],
//   floor point = D(rho) (pixel - center) / rho   (robot frame, see omni_camera.hpp).
//
// Optionally the calibration holds a tilt of the view (a mirror or camera mounted a little
// askew, which no radial profile can follow): the radial model gives the ray an untilted
// mirror would see, (D(rho) (pixel - center) / rho, -h) from the viewpoint at height h, and
// the tilt turns it, by `about_x` about the robot's x axis after `about_y` about its y
// axis, before it meets the floor. Without a tilt both maps are the radial model's alone.
//
// The radius is scaled by rho_max so that the normal equations stay well conditioned at
// degree 8 and above (a raw Vandermonde matrix in pixels spans 1 ... 350^8). The fit uses
// a column-pivoting QR, not the normal equations. The calibration is valid only on the
// radii it was fitted over and says none elsewhere.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "omnipitch/mirror/radial_model.hpp"

namespace omnipitch {

class CameraModel;

struct RadialSample {
  double radius_px;   // distance from the calibration center, pixels
  double distance_m;  // floor distance from the robot, metres
};

/// The tilt of the view (see above).
struct ViewTilt {
  double viewpoint_height_m = 0;  // the viewpoint's height above the floor
  double about_x_rad = 0;
  double about_y_rad = 0;
};

/// How well a calibration is known at a floor distance: the standard deviation of the
/// distance it gives there (`calib refine` and `calib bootstrap` write it: the refits
/// without each pose), metres.
struct FloorSd {
  double distance_m = 0;
  double sd_m = 0;
  friend bool operator==(const FloorSd& a, const FloorSd& b) {
    return a.distance_m == b.distance_m && a.sd_m == b.sd_m;
  }
};

/// The sd at `distance_m`: linearly between the listed distances, the nearest one's beyond
/// them; 0 when none is said.
double floorSdAt(const std::vector<FloorSd>& floor_sd, double distance_m);

/// The largest radius a calibration may hold for: the diagonal of a kMaxImageSidePx square.
constexpr double kMaxCalibrationRadiusPx = 23170.0;

class RadialCalibration {
 public:
  /// Coefficients of the polynomial in rho / max_radius_px, lowest power first.
  RadialCalibration(Eigen::Vector2d center_px, double max_radius_px,
                    std::vector<double> coefficients);

  const Eigen::Vector2d& center() const { return center_px_; }
  double maxRadiusPx() const { return max_radius_px_; }
  /// The smallest radius the calibration holds for (0 by default): a carpet's first ring,
  /// inside which a polynomial through the rings and the center is not to be trusted.
  double minRadiusPx() const { return min_radius_px_; }
  /// Throws InputError unless 0 <= radius < maxRadiusPx().
  void setMinRadiusPx(double radius_px);
  /// The same D(rho) held to a smaller reach (the coefficients rescaled to it). Throws
  /// InputError unless minRadiusPx() < radius_px <= maxRadiusPx().
  RadialCalibration truncated(double max_radius_px) const;
  /// The first radius from minRadiusPx() out, in `step_px` steps, where D stops growing
  /// (a floor farther out must be seen farther out); none if it grows all the way.
  std::optional<double> firstFallPx(double step_px = 0.25) const;
  int degree() const { return static_cast<int>(coefficients_.size()) - 1; }
  const std::vector<double>& coefficients() const { return coefficients_; }

  const std::optional<ViewTilt>& tilt() const { return tilt_; }
  /// Throws InputError unless the height is > 0 and both angles are finite
  /// and under 20 degrees.
  void setTilt(std::optional<ViewTilt> tilt);

  /// D(rho), metres; none outside [minRadiusPx(), maxRadiusPx()]. The radial profile
  /// alone: with a tilt, the floor points are pixelToFloor's.
  std::optional<double> distance(double radius_px) const;
  /// Its inverse: the radius at which D reaches `distance_m`, within 1e-9 px, by Newton's
  /// steps kept inside a bisection bracket (D rises over the fitted range for any sane
  /// calibration); none outside [D(min), D(max)].
  std::optional<double> radiusAt(double distance_m) const;
  /// The floor one pixel spans radially where D reaches `distance_m`: D'(rho), metres per
  /// pixel; none where radiusAt has none.
  std::optional<double> floorPerPixelM(double distance_m) const;
  /// Floor point (robot frame, metres) at a pixel; none outside the fitted radii (or, with
  /// a tilt, where the turned ray misses the floor).
  std::optional<Eigen::Vector2d> pixelToFloor(const Eigen::Vector2d& pixel) const;
  /// The tilt's map from the untilted floor point to the tilted one (the identity without
  /// a tilt); none where the turned ray misses the floor. Its inverse: untilt().
  std::optional<Eigen::Vector2d> tiltFloor(const Eigen::Vector2d& untilted) const;
  std::optional<Eigen::Vector2d> untilt(const Eigen::Vector2d& p_on_floor) const;
  /// The inverse: the pixel that sees a floor point, its radius from radiusAt; none
  /// beyond the fitted range.
  std::optional<Eigen::Vector2d> floorToPixel(const Eigen::Vector2d& p_on_floor) const;

  /// How well it is known by distance (ascending distances); empty: not said, taken as
  /// exact. Throws InputError unless the distances are positive, finite and ascending
  /// and every sd finite in [0, 10] m.
  const std::vector<FloorSd>& floorSd() const { return floor_sd_; }
  void setFloorSd(std::vector<FloorSd> floor_sd);

  /// The image mask that goes with this calibration (a PNG, 0 at the static pixels to
  /// ignore: the robot's body, the mirror's struts); empty if none. A path as usable from
  /// the working directory; in the file, the "mask" key holds it relative to the
  /// calibration file's folder, so the two travel together.
  const std::string& maskPath() const { return mask_path_; }
  void setMaskPath(std::string path) { mask_path_ = std::move(path); }

  /// The size of the frames it was made for (width, height, pixels); none where not said
  /// (a file written before it was kept, or a calibration fitted without frames:
  /// `calib fit` from samples or a table without --image-size). The file's key
  /// "image_size_px". Throws InputError unless both are 1 .. kMaxImageSidePx and the
  /// center lies inside.
  const std::optional<Eigen::Vector2i>& imageSize() const { return image_size_px_; }
  void setImageSize(std::optional<Eigen::Vector2i> size_px);
  /// Throws InputError naming `frame` and `calibration` (its file, say) unless a frame of
  /// `width` x `height` pixels fits: the calibration's size where it has one, else a frame
  /// that holds its center.
  void checkFrame(const std::string& frame, int width, int height,
                  const std::string& calibration = "the calibration") const;

  /// `json_folder`: the folder relative paths in the JSON are written from (the mask's).
  nlohmann::json toJson(const std::string& json_folder = ".") const;
  /// Throws SpecError naming `source` and the field; relative paths in the JSON are
  /// relative to `source`'s folder.
  static RadialCalibration fromJson(const nlohmann::json& json, const std::string& source);
  /// Writes the file whole or not at all.
  void save(const std::string& path) const;
  static RadialCalibration load(const std::string& path);

  /// The same calibration: every parameter equal (center, reach, smallest radius,
  /// coefficients, tilt, mask, floor sd, image size).
  friend bool operator==(const RadialCalibration& a, const RadialCalibration& b);

 private:
  Eigen::Vector2d center_px_;
  double max_radius_px_;
  double min_radius_px_ = 0.0;
  std::vector<double> coefficients_;
  std::string mask_path_;
  std::optional<ViewTilt> tilt_;
  std::vector<FloorSd> floor_sd_;
  std::optional<Eigen::Vector2i> image_size_px_;
};

struct CalibrationFit {
  RadialCalibration calibration;
  std::vector<RadialSample> samples;
  std::vector<double> residual_m;  // fitted minus sampled distance, one per sample
  double rms_m;
  double max_abs_m;

  /// Largest |residual| among samples with distance in [from_m, to_m]; none if no sample.
  std::optional<double> maxAbsResidual(double from_m, double to_m) const;
};

/// Least-squares fit of a degree-`degree` polynomial. Throws InputError when
/// the degree is below 1 or the samples have fewer distinct radii than degree + 1.
CalibrationFit fitRadialCalibration(const std::vector<RadialSample>& samples, int degree,
                                    const Eigen::Vector2d& center_px);

/// Samples of the camera's radial profile, as a calibration carpet would give them:
/// `radii` radii evenly from the center out to the radius where the floor is
/// `max_distance_m` away, on `azimuths` directions each, floor distances from the
/// camera model in force (exact reflection for non-ideal mountings). Throws
/// InputError if the floor at `max_distance_m` is not seen in every direction.
std::vector<RadialSample> sampleRadialProfile(const CameraModel& camera, double max_distance_m,
                                              int radii, int azimuths);

/// A calibration against the camera it stands for: the largest floor distance between a
/// floor point and where the calibration puts the pixel that sees it, over points every
/// 0.25 m from 0.5 m out to `max_distance_m` on 8 azimuths, those the camera sees and the
/// calibration holds for; 0 when there are none. The one calibration-error metric of
/// reports and sweeps.
double calibrationFloorErrorM(const CameraModel& camera, const RadialCalibration& calibration,
                              double max_distance_m);

/// The farthest floor distance a calibration is fitted to (a field's far corner from its
/// other end is 30 m; beyond 100 m a pixel spans metres).
constexpr double kMaxCalibrationDistanceM = 100.0;

/// The calibration fitted when nothing else is asked for, wherever one is (the CLI, the
/// harness, sweeps): the paper's degree 8, out to 10 m (a robot at the center of an
/// 18 x 12 m field sees its corners 10.8 m away; farther, a pixel spans decimetres).
constexpr int kDefaultCalibrationDegree = 8;
constexpr double kDefaultCalibrationDistanceM = 10.0;

/// The calibration the localizer uses by default for a camera: degree `degree`, fitted
/// on sampleRadialProfile(camera, max_distance_m, 400, azimuths). Throws
/// InputError unless 0 < max_distance_m <= kMaxCalibrationDistanceM.
CalibrationFit calibrateCamera(const CameraModel& camera, int degree = kDefaultCalibrationDegree,
                               double max_distance_m = kDefaultCalibrationDistanceM);

}  // namespace omnipitch

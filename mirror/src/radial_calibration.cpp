#include "omnipitch/mirror/radial_calibration.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <utility>

#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/units.hpp"
#include "omnipitch/mirror/camera_model.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"
#include "omnipitch/mirror/radial_model.hpp"

namespace omnipitch {
namespace {

// Slack on the fitted range, so that the outermost sample evaluates.
constexpr double kRangeSlackPx = 1e-9;

}  // namespace

RadialCalibration::RadialCalibration(Eigen::Vector2d center_px, double max_radius_px,
                                     std::vector<double> coefficients)
    : center_px_(std::move(center_px)),
      max_radius_px_(max_radius_px),
      coefficients_(std::move(coefficients)) {
  // Bounded by the diagonal of the largest image a mirror spec may give: the radius is
  // walked in quarter pixels (firstFallPx, calib compare), 1e300 never ended.
  if (!(max_radius_px_ > 0.0 && max_radius_px_ <= kMaxCalibrationRadiusPx)) {
    std::ostringstream msg;
    msg << "calibration max_radius_px must be in (0, " << kMaxCalibrationRadiusPx << "], got "
        << max_radius_px_;
    throw InputError(msg.str());
  }
  if (coefficients_.size() < 2) throw InputError("calibration needs degree >= 1");
  for (double c : coefficients_) {
    if (!std::isfinite(c)) throw InputError("calibration coefficient is not finite");
  }
  if (!center_px_.allFinite()) throw InputError("calibration center is not finite");
}

void RadialCalibration::setMinRadiusPx(double radius_px) {
  if (!(radius_px >= 0.0 && radius_px < max_radius_px_))
    throw InputError("calibration min_radius_px must be in [0, " + std::to_string(max_radius_px_) +
                     "), got " + std::to_string(radius_px));
  min_radius_px_ = radius_px;
}

void RadialCalibration::setTilt(std::optional<ViewTilt> tilt) {
  if (tilt) {
    constexpr double kMaxRad = 20.0 * kRadPerDeg;
    if (!(tilt->viewpoint_height_m > 0.0) || !std::isfinite(tilt->viewpoint_height_m))
      throw InputError("calibration tilt: viewpoint_height_m must be > 0");
    if (!(std::abs(tilt->about_x_rad) < kMaxRad) || !(std::abs(tilt->about_y_rad) < kMaxRad))
      throw InputError("calibration tilt: angles must be finite and under 20 degrees");
  }
  tilt_ = tilt;
}

std::optional<Eigen::Vector2d> RadialCalibration::tiltFloor(const Eigen::Vector2d& untilted) const {
  if (!tilt_) return untilted;
  return tiltFloorPoint(untilted, tilt_->viewpoint_height_m,
                        tiltRotation(tilt_->about_x_rad, tilt_->about_y_rad));
}

std::optional<Eigen::Vector2d> RadialCalibration::untilt(const Eigen::Vector2d& p_on_floor) const {
  if (!tilt_) return p_on_floor;
  const double h = tilt_->viewpoint_height_m;
  const Eigen::Vector3d d = tiltRotation(tilt_->about_x_rad, tilt_->about_y_rad).transpose() *
                            Eigen::Vector3d(p_on_floor.x(), p_on_floor.y(), -h);
  if (!(d.z() < 0.0)) return std::nullopt;
  return Eigen::Vector2d(-h * d.x() / d.z(), -h * d.y() / d.z());
}

RadialCalibration RadialCalibration::truncated(double max_radius_px) const {
  if (!(max_radius_px > min_radius_px_ && max_radius_px <= max_radius_px_))
    throw InputError("calibration reach " + std::to_string(max_radius_px) +
                     " px: expected in (min_radius_px, max_radius_px]");
  std::vector<double> c = coefficients_;
  const double ratio = max_radius_px / max_radius_px_;
  double power = 1.0;
  for (double& ck : c) {
    ck *= power;
    power *= ratio;
  }
  RadialCalibration out(center_px_, max_radius_px, std::move(c));
  out.min_radius_px_ = min_radius_px_;
  out.mask_path_ = mask_path_;
  out.tilt_ = tilt_;
  out.floor_sd_ = floor_sd_;
  out.image_size_px_ = image_size_px_;
  return out;
}

std::optional<double> RadialCalibration::firstFallPx(double step_px) const {
  for (double r = min_radius_px_; r + step_px <= max_radius_px_; r += step_px) {
    if (*distance(r + step_px) <= *distance(r)) return r;
  }
  return std::nullopt;
}

std::optional<double> RadialCalibration::distance(double radius_px) const {
  if (!(radius_px >= min_radius_px_ - kRangeSlackPx && radius_px <= max_radius_px_ + kRangeSlackPx))
    return std::nullopt;
  return radialPolynomial(coefficients_, radius_px / max_radius_px_).value;
}

std::optional<Eigen::Vector2d> RadialCalibration::pixelToFloor(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d offset = pixel - center_px_;
  const double rho = offset.norm();
  const std::optional<double> d = distance(rho);
  if (!d) return std::nullopt;
  if (rho == 0.0) return tiltFloor(Eigen::Vector2d::Zero());  // only with min_radius_px 0
  return tiltFloor(*d / rho * offset);
}

std::optional<Eigen::Vector2d> RadialCalibration::floorToPixel(
    const Eigen::Vector2d& p_tilted) const {
  const std::optional<Eigen::Vector2d> untilted = untilt(p_tilted);
  if (!untilted) return std::nullopt;
  const Eigen::Vector2d& p_on_floor = *untilted;
  const double d = p_on_floor.norm();
  if (d == 0.0 && min_radius_px_ == 0.0) return center_px_;
  const std::optional<double> rho = radiusAt(d);
  if (!rho) return std::nullopt;
  return center_px_ + *rho / d * p_on_floor;
}

std::optional<double> RadialCalibration::radiusAt(double distance_m) const {
  double lo = min_radius_px_, hi = max_radius_px_;
  const double d_lo = *distance(lo), d_hi = *distance(hi);
  if (!(distance_m >= d_lo && distance_m <= d_hi)) return std::nullopt;
  // Newton's steps on D(rho) - d inside a bracket that each step narrows: a step that
  // would leave the bracket, or a D that does not rise there, bisects instead. It takes a
  // handful of evaluations where bisection to the same 1e-9 px took about forty.
  double rho = d_hi > d_lo ? lo + (distance_m - d_lo) / (d_hi - d_lo) * (hi - lo) : 0.5 * (lo + hi);
  for (int it = 0; it < 100 && hi - lo > 1e-9; ++it) {
    const auto [d, slope_per_unit] = radialPolynomial(coefficients_, rho / max_radius_px_);
    const double f = d - distance_m;
    if (f == 0.0) return rho;
    (f < 0.0 ? lo : hi) = rho;
    const double slope = slope_per_unit / max_radius_px_;
    double next = rho - f / slope;
    if (!(slope > 0.0) || !(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool converged = std::abs(next - rho) <= 1e-9;
    rho = next;
    if (converged) break;
  }
  return rho;
}

std::optional<double> RadialCalibration::floorPerPixelM(double distance_m) const {
  const std::optional<double> rho = radiusAt(distance_m);
  if (!rho) return std::nullopt;
  return radialPolynomial(coefficients_, *rho / max_radius_px_).slope / max_radius_px_;
}

void RadialCalibration::setFloorSd(std::vector<FloorSd> floor_sd) {
  for (std::size_t i = 0; i < floor_sd.size(); ++i) {
    const FloorSd& f = floor_sd[i];
    if (!(std::isfinite(f.distance_m) && f.distance_m > 0) ||
        (i > 0 && !(f.distance_m > floor_sd[i - 1].distance_m)))
      throw InputError("floor sd: distance " + std::to_string(f.distance_m) +
                       " m: expected positive, finite and ascending");
    if (!(f.sd_m >= 0 && f.sd_m <= 10))
      throw InputError("floor sd: " + std::to_string(f.sd_m) + " m at " +
                       std::to_string(f.distance_m) + " m: expected 0 .. 10 m");
  }
  floor_sd_ = std::move(floor_sd);
}

double floorSdAt(const std::vector<FloorSd>& floor_sd, double distance_m) {
  if (floor_sd.empty()) return 0.0;
  if (distance_m <= floor_sd.front().distance_m) return floor_sd.front().sd_m;
  for (std::size_t i = 1; i < floor_sd.size(); ++i) {
    const FloorSd &a = floor_sd[i - 1], &b = floor_sd[i];
    if (distance_m <= b.distance_m)
      return a.sd_m +
             (b.sd_m - a.sd_m) * (distance_m - a.distance_m) / (b.distance_m - a.distance_m);
  }
  return floor_sd.back().sd_m;
}

namespace {
// Whether `center` (pixels) lies on a pixel of a `width` x `height` image.
bool centerWithin(const Eigen::Vector2d& center, int width, int height) {
  return center.x() >= 0 && center.y() >= 0 && center.x() <= width - 1 && center.y() <= height - 1;
}
}  // namespace

void RadialCalibration::setImageSize(std::optional<Eigen::Vector2i> size_px) {
  if (size_px) {
    const int w = size_px->x(), h = size_px->y();
    if (w < 1 || h < 1 || w > kMaxImageSidePx || h > kMaxImageSidePx) {
      throw InputError("image size " + std::to_string(w) + "x" + std::to_string(h) +
                       ": expected 1 .. " + std::to_string(kMaxImageSidePx) + " px a side");
    }
    if (!centerWithin(center_px_, w, h)) {
      std::ostringstream msg;
      msg << "image size " << w << "x" << h << ": the center (" << center_px_.x() << ", "
          << center_px_.y() << ") px lies outside it";
      throw InputError(msg.str());
    }
  }
  image_size_px_ = size_px;
}

void RadialCalibration::checkFrame(const std::string& frame, int width, int height,
                                   const std::string& calibration) const {
  if (image_size_px_) {
    if (width != image_size_px_->x() || height != image_size_px_->y()) {
      throw InputError(frame + ": the frame is " + std::to_string(width) + "x" +
                       std::to_string(height) + " px, " + calibration + " is for " +
                       std::to_string(image_size_px_->x()) + "x" +
                       std::to_string(image_size_px_->y()) + " px frames");
    }
    return;
  }
  if (!centerWithin(center_px_, width, height)) {
    std::ostringstream msg;
    msg << frame << ": the frame is " << width << "x" << height
        << " px and does not hold the center of " << calibration << " (" << center_px_.x() << ", "
        << center_px_.y() << ") px";
    throw InputError(msg.str());
  }
}

nlohmann::json RadialCalibration::toJson(const std::string& json_folder) const {
  nlohmann::json j = {{"type", "radial_polynomial"},
                      {"center_px", {center_px_.x(), center_px_.y()}},
                      {"max_radius_px", max_radius_px_},
                      {"degree", degree()},
                      {"coefficients_m", coefficients_}};
  if (min_radius_px_ > 0.0) j["min_radius_px"] = min_radius_px_;
  if (image_size_px_) j["image_size_px"] = {image_size_px_->x(), image_size_px_->y()};
  if (tilt_) {
    j["tilt"] = {{"viewpoint_height_m", tilt_->viewpoint_height_m},
                 {"about_x_deg", tilt_->about_x_rad * kDegPerRad},
                 {"about_y_deg", tilt_->about_y_rad * kDegPerRad}};
  }
  if (!floor_sd_.empty()) {
    std::vector<double> distances, sds;
    for (const FloorSd& f : floor_sd_) {
      distances.push_back(f.distance_m);
      sds.push_back(f.sd_m);
    }
    j["floor_sd"] = {{"distances_m", distances}, {"sd_m", sds}};
  }
  if (!mask_path_.empty()) {
    namespace fs = std::filesystem;
    const fs::path folder = fs::absolute(json_folder.empty() ? "." : json_folder);
    j["mask"] = fs::absolute(mask_path_)
                    .lexically_normal()
                    .lexically_proximate(folder.lexically_normal())
                    .generic_string();
  }
  return j;
}

RadialCalibration RadialCalibration::fromJson(const nlohmann::json& json,
                                              const std::string& source) {
  JsonObjectReader r(json, source);
  if (r.string("type") != "radial_polynomial") r.fail("type", "expected \"radial_polynomial\"");
  const std::vector<double> center = r.numbers("center_px");
  if (center.size() != 2) r.fail("center_px", "expected [u, v]");
  const double max_radius = r.number("max_radius_px");
  const int degree = r.integer("degree");
  std::vector<double> coefficients = r.numbers("coefficients_m");
  if (degree < 1 || static_cast<int>(coefficients.size()) != degree + 1) {
    r.fail("coefficients_m", "expected degree + 1 = " + std::to_string(degree + 1) +
                                 " coefficients, got " + std::to_string(coefficients.size()));
  }
  if (!(max_radius > 0.0 && max_radius <= kMaxCalibrationRadiusPx)) {
    std::ostringstream msg;
    msg << "expected a radius in (0, " << kMaxCalibrationRadiusPx << "] px, got " << max_radius;
    r.fail("max_radius_px", msg.str());
  }
  const std::string mask = r.string("mask", "");
  std::optional<Eigen::Vector2i> image_size;
  if (r.has("image_size_px")) {
    const std::vector<double> size = r.numbers("image_size_px");
    const auto whole = [](double v) {
      return v >= 1 && v <= kMaxImageSidePx && v == std::floor(v);
    };
    if (size.size() != 2 || !whole(size[0]) || !whole(size[1]))
      r.fail("image_size_px",
             "expected [width, height], whole pixels 1 .. " + std::to_string(kMaxImageSidePx));
    image_size = Eigen::Vector2i(static_cast<int>(size[0]), static_cast<int>(size[1]));
  }
  const double min_radius = r.number("min_radius_px", 0.0);
  if (!(min_radius >= 0.0 && min_radius < max_radius))
    r.fail("min_radius_px", "expected a radius in [0, max_radius_px)");
  std::optional<ViewTilt> tilt;
  if (r.has("tilt")) {
    JsonObjectReader t = r.object("tilt");
    tilt = ViewTilt{t.number("viewpoint_height_m"), t.number("about_x_deg") * kRadPerDeg,
                    t.number("about_y_deg") * kRadPerDeg};
    t.finish();
  }
  std::vector<FloorSd> floor_sd;
  if (r.has("floor_sd")) {
    JsonObjectReader f = r.object("floor_sd");
    const std::vector<double> distances = f.numbers("distances_m"), sds = f.numbers("sd_m");
    if (distances.size() != sds.size())
      f.fail("sd_m", "expected one per distance (" + std::to_string(distances.size()) + ")");
    for (std::size_t i = 0; i < distances.size(); ++i) floor_sd.push_back({distances[i], sds[i]});
    f.finish();
  }
  r.finish();
  RadialCalibration calibration = [&] {
    try {
      return RadialCalibration({center[0], center[1]}, max_radius, std::move(coefficients));
    } catch (const InputError& e) {
      throw SpecError(source + ": " + e.what());  // a center or coefficient that is not finite
    }
  }();
  calibration.setMinRadiusPx(min_radius);
  try {
    calibration.setTilt(tilt);
  } catch (const InputError& e) {
    r.fail("tilt", e.what());
  }
  try {
    calibration.setFloorSd(std::move(floor_sd));
  } catch (const InputError& e) {
    r.fail("floor_sd", e.what());
  }
  try {
    calibration.setImageSize(image_size);
  } catch (const InputError& e) {
    r.fail("image_size_px", e.what());
  }
  if (!mask.empty()) {
    const std::filesystem::path folder = std::filesystem::path(source).parent_path();
    calibration.setMaskPath((folder / mask).lexically_normal().generic_string());
  }
  return calibration;
}

void RadialCalibration::save(const std::string& path) const {
  writeFileAtomically(path,
                      toJson(std::filesystem::path(path).parent_path().string()).dump(2) + "\n");
}

RadialCalibration RadialCalibration::load(const std::string& path) {
  return fromJson(readJsonFile(path), path);
}

std::optional<double> CalibrationFit::maxAbsResidual(double from_m, double to_m) const {
  std::optional<double> worst;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double d = samples[i].distance_m;
    if (d < from_m || d > to_m) continue;
    worst = std::max(worst.value_or(0.0), std::abs(residual_m[i]));
  }
  return worst;
}

CalibrationFit fitRadialCalibration(const std::vector<RadialSample>& samples, int degree,
                                    const Eigen::Vector2d& center_px) {
  if (degree < 1)
    throw InputError("calibration degree must be >= 1, got " + std::to_string(degree));
  std::set<double> radii;
  double max_radius = 0.0;
  for (const RadialSample& s : samples) {
    if (!std::isfinite(s.radius_px) || !std::isfinite(s.distance_m) || s.radius_px < 0.0) {
      throw InputError("calibration sample is not a finite (radius >= 0, distance) pair");
    }
    radii.insert(s.radius_px);
    max_radius = std::max(max_radius, s.radius_px);
  }
  if (static_cast<int>(radii.size()) < degree + 1) {
    std::ostringstream msg;
    msg << "calibration degree " << degree << " needs samples at >= " << degree + 1
        << " distinct radii, got " << radii.size();
    throw InputError(msg.str());
  }

  const int n = static_cast<int>(samples.size());
  Eigen::MatrixXd vander(n, degree + 1);
  Eigen::VectorXd target(n);
  for (int i = 0; i < n; ++i) {
    const double x = samples[i].radius_px / max_radius;
    double power = 1.0;
    for (int k = 0; k <= degree; ++k, power *= x) vander(i, k) = power;
    target[i] = samples[i].distance_m;
  }
  const Eigen::VectorXd coeffs = vander.colPivHouseholderQr().solve(target);
  const Eigen::VectorXd residual = vander * coeffs - target;

  return CalibrationFit{
      RadialCalibration(center_px, max_radius,
                        std::vector<double>(coeffs.data(), coeffs.data() + coeffs.size())),
      samples, std::vector<double>(residual.data(), residual.data() + residual.size()),
      std::sqrt(residual.squaredNorm() / n), residual.cwiseAbs().maxCoeff()};
}

std::vector<RadialSample> sampleRadialProfile(const CameraModel& camera, double max_distance_m,
                                              int radii, int azimuths) {
  if (radii < 2 || azimuths < 1) throw InputError("sampleRadialProfile: radii >= 2, azimuths >= 1");
  if (!(max_distance_m > 0.0) || !(max_distance_m <= camera.floorRangeM())) {
    std::ostringstream msg;
    msg << "calibration range " << max_distance_m << " m: the floor is seen all around only out to "
        << camera.floorRangeM() << " m";
    throw InputError(msg.str());
  }
  // The radius where the floor is max_distance_m away, along each azimuth.
  std::vector<RadialSample> samples;
  samples.reserve(static_cast<std::size_t>(radii) * azimuths);
  for (int a = 0; a < azimuths; ++a) {
    const double phi = 2.0 * M_PI * a / azimuths;
    const Eigen::Vector2d dir(std::cos(phi), std::sin(phi));
    const std::optional<Eigen::Vector2d> far = camera.floorToPixel(max_distance_m * dir);
    if (!far) throw InputError("sampleRadialProfile: the far floor point is not seen");
    const double rho_max = (*far - camera.center()).norm();
    const Eigen::Vector2d pixel_dir = (*far - camera.center()) / rho_max;
    for (int i = 0; i < radii; ++i) {
      const double rho = rho_max * i / (radii - 1);
      const std::optional<Eigen::Vector2d> floor =
          camera.pixelToFloor(camera.center() + rho * pixel_dir);
      if (!floor) continue;
      samples.push_back({rho, floor->norm()});
    }
  }
  return samples;
}

CalibrationFit calibrateCamera(const CameraModel& camera, int degree, double max_distance_m) {
  if (!(max_distance_m > 0 && max_distance_m <= kMaxCalibrationDistanceM))
    throw InputError("calibration distance " + std::to_string(max_distance_m) +
                     " m: expected (0, 100]");
  const int azimuths = camera.isRadial() ? 1 : 16;
  return fitRadialCalibration(sampleRadialProfile(camera, max_distance_m, 400, azimuths), degree,
                              camera.center());
}

double calibrationFloorErrorM(const CameraModel& camera, const RadialCalibration& calibration,
                              double max_distance_m) {
  double worst = 0.0;
  for (double d = 0.5; d <= max_distance_m + 1e-9; d += 0.25) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector2d p = d * Eigen::Vector2d(std::cos(k * M_PI / 4), std::sin(k * M_PI / 4));
      const std::optional<Eigen::Vector2d> pixel = camera.floorToPixel(p);
      if (!pixel) continue;
      if (const std::optional<Eigen::Vector2d> back = calibration.pixelToFloor(*pixel))
        worst = std::max(worst, (*back - p).norm());
    }
  }
  return worst;
}

bool operator==(const RadialCalibration& a, const RadialCalibration& b) {
  const auto tilt = [](const RadialCalibration& c) {
    return c.tilt_ ? std::array<double, 3>{c.tilt_->viewpoint_height_m, c.tilt_->about_x_rad,
                                           c.tilt_->about_y_rad}
                   : std::array<double, 3>{0, 0, 0};
  };
  return a.center_px_ == b.center_px_ && a.max_radius_px_ == b.max_radius_px_ &&
         a.min_radius_px_ == b.min_radius_px_ && a.coefficients_ == b.coefficients_ &&
         a.tilt_.has_value() == b.tilt_.has_value() && tilt(a) == tilt(b) &&
         a.mask_path_ == b.mask_path_ && a.floor_sd_ == b.floor_sd_ &&
         a.image_size_px_ == b.image_size_px_;
}

}  // namespace omnipitch

#include "omnipitch/calib/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "omnipitch/calib/carpet.hpp"
#include "omnipitch/calib/center_fit.hpp"
#include "omnipitch/calib/distance_table.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/localizer/image_file.hpp"

namespace omnipitch {
namespace {

// The bands `calib fit` reports its residuals in, metres.
constexpr std::pair<double, double> kResidualBands[] = {{0.0, 1.0},  {1.0, 2.0},  {2.0, 3.0},
                                                        {3.0, 4.0},  {4.0, 6.0},  {6.0, 8.0},
                                                        {8.0, 10.0}, {10.0, 15.0}};

}  // namespace

void CalibrationFitOptions::check() const {
  const auto fail = [](const std::string& what) { throw InputError(what); };
  if (path.empty()) fail("calibration fit: no source file given");
  if (source == CalibrationSource::kCarpet && rings_m.empty())
    fail("calibration fit: a carpet needs its rings' distances (rings_m)");
  for (std::size_t i = 0; i < rings_m.size(); ++i) {
    if (!(rings_m[i] > 0) || (i > 0 && !(rings_m[i] > rings_m[i - 1])))
      fail("calibration fit: rings_m must be positive and increasing");
  }
  if (fit_center && source == CalibrationSource::kSamples)
    fail("calibration fit: fit_center needs pixels: a table or a carpet, not samples");
  if (!center_px.allFinite()) fail("calibration fit: center_px must be finite");
  if (origin_px && !origin_px->allFinite()) fail("calibration fit: origin_px must be finite");
  if (!(table_unit_m > 0)) fail("calibration fit: table_unit_m must be > 0");
  if (degree < 1 || degree > 20)
    fail("calibration fit: degree " + std::to_string(degree) + ": expected 1 .. 20");
  if (!(max_distance_m > 0) || !std::isfinite(max_distance_m))
    fail("calibration fit: max_distance_m must be a positive number");
  if (robust_passes < 0) fail("calibration fit: robust_passes must be >= 0");
}

namespace {

// What a source gives: radial samples about the center (fitted if asked) and the center
// fit's figures.
struct SourceSamples {
  std::vector<RadialSample> samples;
  Eigen::Vector2d center;
  std::vector<RadialSample> rings;  // a carpet's, in order
  int robust_passes = 0;
  int center_iterations = 0;
  double last_step_px = 0.0;
  bool converged = true;

  void take(const CenterFit& c) {
    center_iterations = c.iterations;
    last_step_px = c.last_step_px;
    converged = c.converged;
  }
};

SourceSamples samplesFrom(const CalibrationFitOptions& o) {
  SourceSamples out;
  out.center = o.center_px;
  out.robust_passes = o.robust_passes;
  if (o.source == CalibrationSource::kCarpet) {
    const cv::Mat grey = readImageFile(o.path, ImageColor::kGrey);
    // The carpet image is a crop around the mirror center unless its origin is given.
    const Eigen::Vector2d origin = o.origin_px.value_or(
        Eigen::Vector2d(o.center_px - Eigen::Vector2d(grey.cols / 2, grey.rows / 2)));
    Eigen::Vector2d in_carpet = o.center_px - origin;
    // The rings are traced along rays from the center, so a moved center is traced again.
    for (int pass = 0; o.fit_center && pass < 3; ++pass) {
      const CenterFit c = fitRadialCalibrationAndCenter(
          ringPointsFromCarpet(grey, in_carpet, o.rings_m, o.path), o.degree, in_carpet);
      in_carpet = c.fit.calibration.center();
      out.take(c);
    }
    out.center = in_carpet + origin;
    out.samples = ringsFromCarpet(grey, in_carpet, o.rings_m, o.path);
    out.rings.assign(out.samples.begin() + 1, out.samples.end());  // the first: the anchor
    out.robust_passes = 0;  // a handful of exact samples: none to spare
  } else if (o.source == CalibrationSource::kSamples) {
    for (const RadialSample& s : readRadialSamplesCsv(o.path)) {
      if (s.distance_m <= o.max_distance_m) out.samples.push_back(s);
    }
  } else {
    const std::vector<PixelSample> pixels =
        readDistanceTablePixels(o.path, o.origin_px, o.center_px, o.table_unit_m, o.max_distance_m);
    if (o.fit_center) {
      const CenterFit c = fitRadialCalibrationAndCenter(pixels, o.degree, o.center_px);
      out.center = c.fit.calibration.center();
      out.take(c);
    }
    out.samples = radialSamples(pixels, out.center);
  }
  return out;
}

// Fit, drop the samples more than 3 robust sigmas (and 5 cm) off, fit again, `passes`
// times at most; `samples` keeps those of the last fit.
CalibrationFit robustFit(std::vector<RadialSample>* samples, int degree,
                         const Eigen::Vector2d& center, int passes) {
  CalibrationFit fit = fitRadialCalibration(*samples, degree, center);
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<double> abs_res;
    for (const double r : fit.residual_m) abs_res.push_back(std::abs(r));
    std::nth_element(abs_res.begin(), abs_res.begin() + abs_res.size() / 2, abs_res.end());
    const double limit = std::max(0.05, 3.0 * 1.4826 * abs_res[abs_res.size() / 2]);
    std::vector<RadialSample> kept;
    for (std::size_t i = 0; i < samples->size(); ++i) {
      if (std::abs(fit.residual_m[i]) <= limit) kept.push_back((*samples)[i]);
    }
    if (kept.size() == samples->size()) break;
    *samples = std::move(kept);
    fit = fitRadialCalibration(*samples, degree, center);
  }
  return fit;
}

}  // namespace

CalibrationReport fitCalibration(const CalibrationFitOptions& o) {
  o.check();
  SourceSamples source = samplesFrom(o);
  std::vector<RadialSample>& samples = source.samples;
  const Eigen::Vector2d center = source.center;
  const std::size_t read = samples.size();
  CalibrationFit fit = robustFit(&samples, o.degree, center, source.robust_passes);
  // The calibration holds from the innermost measured radius out. Inside a carpet's first
  // ring nothing was measured (the center sample only anchors the polynomial): it is held
  // a quarter of the ring spacing inside the first ring (a 1 m center circle seen from
  // its center has its inner edge there), no farther.
  const bool carpet = o.source == CalibrationSource::kCarpet;
  double innermost = fit.calibration.maxRadiusPx();
  for (std::size_t i = carpet ? 1 : 0; i < samples.size(); ++i)
    innermost = std::min(innermost, samples[i].radius_px);
  if (carpet && samples.size() > 2)
    innermost -= 0.25 * (samples[2].radius_px - samples[1].radius_px);
  if (innermost < fit.calibration.maxRadiusPx()) fit.calibration.setMinRadiusPx(innermost);
  // A floor distance must grow with the radius; a polynomial may turn near the end of its
  // samples: it is held only to where it still grows.
  const double reach = fit.calibration.maxRadiusPx();
  std::optional<double> truncated_at;
  if (const std::optional<double> fall = fit.calibration.firstFallPx()) {
    if (*fall <= fit.calibration.minRadiusPx())
      throw InputError("the fitted floor distance does not grow with the radius: lower the degree");
    fit.calibration = fit.calibration.truncated(*fall);
    truncated_at = fall;
  }
  if (!o.mask_path.empty()) {
    readImageFile(o.mask_path, ImageColor::kGrey, "mask");  // throws where it cannot be read
    fit.calibration.setMaskPath(o.mask_path);
  }
  fit.calibration.setImageSize(o.image_size_px);
  std::vector<DistanceBandResidual> bands;
  for (const auto& [from, to] : kResidualBands) {
    if (const std::optional<double> r = fit.maxAbsResidual(from, to))
      bands.push_back({from, to, *r});
  }
  return CalibrationReport{std::move(fit),
                           o.center_px,
                           center,
                           o.fit_center,
                           source.converged,
                           source.center_iterations,
                           source.last_step_px,
                           read,
                           read - samples.size(),
                           std::move(source.rings),
                           truncated_at,
                           reach,
                           std::move(bands)};
}

CalibrationComparison compareCalibrations(const RadialCalibration& a, const RadialCalibration& b,
                                          double step_px) {
  if (!(step_px > 0) || !std::isfinite(step_px))
    throw InputError("calibration comparison: the step must be a positive number");
  CalibrationComparison out;
  out.shift_px = b.center() - a.center();
  out.from_px = std::max(a.minRadiusPx(), b.minRadiusPx());
  out.to_px = std::min(a.maxRadiusPx(), b.maxRadiusPx());
  if (!(out.from_px < out.to_px))
    throw InputError("the two calibrations' radius ranges do not overlap");
  // At most 100000 rows: a step of 1e-20 px never advanced r and filled the memory.
  if ((out.to_px - out.from_px) / step_px > 1e5)
    throw InputError("calibration comparison: a step of " + std::to_string(step_px) +
                     " px gives more than 100000 rows from " + std::to_string(out.from_px) +
                     " to " + std::to_string(out.to_px) + " px");
  std::vector<double> radii;
  const double first = std::max(step_px, std::ceil(out.from_px / step_px) * step_px);
  for (int k = 0; first + k * step_px < out.to_px; ++k) radii.push_back(first + k * step_px);
  radii.push_back(out.to_px);  // the common reach itself, where calibrations part most
  for (const double r : radii) out.rows.push_back({r, *a.distance(r), *b.distance(r)});
  out.largest =
      *std::max_element(out.rows.begin(), out.rows.end(), [](const auto& x, const auto& y) {
        return std::abs(x.b_m - x.a_m) < std::abs(y.b_m - y.a_m);
      });
  return out;
}

}  // namespace omnipitch

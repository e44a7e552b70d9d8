#include "omnipitch/harness/calibration_sources.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/localizer/localizer.hpp"

namespace omnipitch {

std::vector<RadialSample> readRadialSamplesCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SpecError(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line.rfind("radius_px,distance_m", 0) != 0)
    throw SpecError(path + ": line 1: expected the header radius_px,distance_m");
  std::vector<RadialSample> out;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::istringstream s(line);
    RadialSample r{};
    char comma = 0;
    if (!(s >> r.radius_px >> comma >> r.distance_m) || comma != ',' || !(r.radius_px >= 0) ||
        !(r.distance_m >= 0))
      throw SpecError(path + ": line " + std::to_string(n) +
                      ": expected radius_px,distance_m (numbers >= 0), got '" + line + "'");
    out.push_back(r);
  }
  if (out.empty()) throw SpecError(path + ": no samples");
  return out;
}

std::vector<RadialSample> readDistanceTable(const std::string& path,
                                            std::optional<Eigen::Vector2d> origin_px,
                                            const Eigen::Vector2d& center_px, double unit_m,
                                            double max_distance_m) {
  return radialSamples(readDistanceTablePixels(path, origin_px, center_px, unit_m, max_distance_m),
                       center_px);
}

std::vector<PixelSample> readDistanceTablePixels(const std::string& path,
                                                 std::optional<Eigen::Vector2d> origin_px,
                                                 const Eigen::Vector2d& center_px, double unit_m,
                                                 double max_distance_m) {
  std::ifstream in(path);
  if (!in) throw SpecError(path + ": cannot open");
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::vector<double> row;
    for (std::string cell; s >> cell;) {
      double v = std::numeric_limits<double>::infinity();
      // inf: no floor there; nan: none either (the center pixel, where a table's distance
      // formula divides by zero).
      if (cell != "inf" && cell != "nan" && cell != "-nan") {
        std::size_t used = 0;
        try {
          v = std::stod(cell, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != cell.size() || !(v >= 0))
          throw SpecError(path + ": line " + std::to_string(rows.size() + 1) + ", column " +
                          std::to_string(row.size() + 1) +
                          ": expected a distance >= 0, inf or nan, got '" + cell + "'");
      }
      row.push_back(v);
    }
    if (!rows.empty() && row.size() != rows.front().size())
      throw SpecError(path + ": line " + std::to_string(rows.size() + 1) + " has " +
                      std::to_string(row.size()) + " numbers, line 1 has " +
                      std::to_string(rows.front().size()));
    rows.push_back(std::move(row));
  }
  if (rows.empty() || rows.front().empty()) throw SpecError(path + ": an empty table");
  const Eigen::Vector2d origin =
      origin_px.value_or(center_px - Eigen::Vector2d(static_cast<double>(rows.front().size() / 2),
                                                     static_cast<double>(rows.size() / 2)));
  std::vector<PixelSample> out;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      const double d = rows[r][c] * unit_m;
      if (!std::isfinite(d) || d > max_distance_m) continue;
      out.push_back({origin + Eigen::Vector2d(static_cast<double>(c), static_cast<double>(r)), d});
    }
  }
  if (out.empty())
    throw SpecError(path + ": no finite distance within " + std::to_string(max_distance_m) + " m");
  return out;
}

std::vector<RadialSample> ringsFromCarpet(const cv::Mat& grey, const Eigen::Vector2d& center_px,
                                          const std::vector<double>& rings_m,
                                          const std::string& source) {
  if (grey.type() != CV_8U) throw std::invalid_argument("carpet image must be 8-bit grey");
  const int max_r =
      static_cast<int>(std::min({center_px.x(), center_px.y(), grey.cols - 1 - center_px.x(),
                                 grey.rows - 1 - center_px.y()}));
  constexpr int kRays = 720;
  std::vector<double> profile(static_cast<std::size_t>(max_r) + 1, 0.0);
  std::vector<double> along(kRays);
  cv::Mat smooth;
  cv::GaussianBlur(grey, smooth, cv::Size(0, 0), 0.8);
  for (int r = 1; r <= max_r; ++r) {
    for (int k = 0; k < kRays; ++k) {
      const double a = 2 * M_PI * k / kRays;
      const cv::Point2f p(static_cast<float>(center_px.x() + r * std::cos(a)),
                          static_cast<float>(center_px.y() + r * std::sin(a)));
      cv::Mat px;
      cv::getRectSubPix(smooth, {1, 1}, p, px, CV_32F);
      along[static_cast<std::size_t>(k)] = px.at<float>(0, 0);
    }
    std::nth_element(along.begin(), along.begin() + kRays / 2, along.end());
    profile[static_cast<std::size_t>(r)] = along[kRays / 2];
  }
  // Peaks: local maxima standing out of the profile, 8 grey levels above the lowest point
  // within 6 px and at least 4 above it on either side (a step up onto a plateau is no
  // ring; the far rings lie only 3 px apart, with shallow valleys between them).
  std::vector<double> peaks;
  for (int r = 3; r + 3 <= max_r && peaks.size() < rings_m.size(); ++r) {
    const double v = profile[static_cast<std::size_t>(r)];
    if (v < profile[static_cast<std::size_t>(r - 1)] ||
        v < profile[static_cast<std::size_t>(r + 1)])
      continue;
    double left = v, right = v;
    for (int d = 1; d <= 6; ++d) {
      left = std::min(left, profile[static_cast<std::size_t>(std::max(1, r - d))]);
      right = std::min(right, profile[static_cast<std::size_t>(std::min(max_r, r + d))]);
    }
    if (v - std::min(left, right) < 8.0 || v - std::max(left, right) < 4.0) continue;
    const double a = profile[static_cast<std::size_t>(r - 1)],
                 c = profile[static_cast<std::size_t>(r + 1)];
    const double den = a - 2 * v + c;
    peaks.push_back(r + (den < 0 ? 0.5 * (a - c) / den : 0.0));
    r += 2;  // one peak per ring
  }
  if (peaks.size() < rings_m.size())
    throw SpecError(source + ": found " + std::to_string(peaks.size()) + " rings of " +
                    std::to_string(rings_m.size()) + " (is the center right?)");
  std::vector<RadialSample> out = {{0.0, 0.0}};
  for (std::size_t i = 0; i < rings_m.size(); ++i) out.push_back({peaks[i], rings_m[i]});
  return out;
}

std::vector<PixelSample> ringPointsFromCarpet(const cv::Mat& grey, const Eigen::Vector2d& center_px,
                                              const std::vector<double>& rings_m,
                                              const std::string& source) {
  const std::vector<RadialSample> rings = ringsFromCarpet(grey, center_px, rings_m, source);
  cv::Mat smooth;
  cv::GaussianBlur(grey, smooth, cv::Size(0, 0), 0.8);
  const auto brightness = [&](const Eigen::Vector2d& p) {
    cv::Mat px;
    cv::getRectSubPix(smooth, {1, 1},
                      cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y())), px,
                      CV_32F);
    return static_cast<double>(px.at<float>(0, 0));
  };
  constexpr int kRays = 720;
  constexpr double kStepPx = 0.5;
  std::vector<PixelSample> out;
  for (std::size_t i = 1; i < rings.size(); ++i) {
    const double radius = rings[i].radius_px;
    double gap = radius - rings[i - 1].radius_px;
    if (i + 1 < rings.size()) gap = std::min(gap, rings[i + 1].radius_px - radius);
    const int half = static_cast<int>(std::clamp(0.45 * gap, 1.0, 4.0) / kStepPx);
    std::vector<double> v(static_cast<std::size_t>(2 * half + 1));
    for (int k = 0; k < kRays; ++k) {
      const double a = 2 * M_PI * k / kRays;
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      for (int j = -half; j <= half; ++j)
        v[static_cast<std::size_t>(j + half)] =
            brightness(center_px + (radius + j * kStepPx) * dir);
      const std::size_t top =
          static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
      if (top == 0 || top + 1 == v.size() || v[top] - std::max(v.front(), v.back()) < 8.0) continue;
      const double den = v[top - 1] - 2 * v[top] + v[top + 1];
      const double shift = den < 0 ? 0.5 * (v[top - 1] - v[top + 1]) / den : 0.0;
      const double r = radius + (static_cast<double>(top) - half + shift) * kStepPx;
      out.push_back({center_px + r * dir, rings[i].distance_m});
    }
  }
  return out;
}

Eigen::Vector3d OcamModel::ray(const Eigen::Vector2d& pixel) const {
  // The toolbox's cam2world: undo the affine distortion, then z from the polynomial.
  const double row = pixel.y() - xc, col = pixel.x() - yc;
  const double inv = 1.0 / (c - d * e);
  const double xp = inv * (row - d * col), yp = inv * (-e * row + c * col);
  const double rho = std::hypot(xp, yp);
  double z = 0.0, power = 1.0;
  for (const double a : pol) {
    z += a * power;
    power *= rho;
  }
  return {xp, yp, z};
}

OcamModel readOcamModel(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SpecError(path + ": cannot open");
  // The data lines in the toolbox's order, comments (#) and blank lines skipped.
  std::vector<std::vector<double>> lines;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    std::vector<double> v;
    for (double x; s >> x;) v.push_back(x);
    if (!s.eof()) throw SpecError(path + ": line " + std::to_string(n) + ": expected numbers");
    lines.push_back(v);
  }
  const char* what[] = {"the direct polynomial", "the inverse polynomial",
                        "the center (row, column)", "the affine parameters c, d, e",
                        "the image size (height, width)"};
  if (lines.size() < 5)
    throw SpecError(path + ": " + what[lines.size()] + " is missing (expected 5 data lines)");
  const auto counted = [&](std::size_t i) {
    const std::vector<double>& v = lines[i];
    if (v.empty() || v[0] < 1 || v[0] != std::floor(v[0]) ||
        v.size() != 1 + static_cast<std::size_t>(v[0]))
      throw SpecError(path + ": " + what[i] + ": expected a count and that many coefficients");
    return std::vector<double>(v.begin() + 1, v.end());
  };
  const auto sized = [&](std::size_t i, std::size_t n) {
    if (lines[i].size() != n)
      throw SpecError(path + ": " + what[i] + ": expected " + std::to_string(n) + " numbers");
    return lines[i];
  };
  OcamModel m;
  m.pol = counted(0);
  counted(1);  // the inverse polynomial: world2cam, not needed here
  const std::vector<double> center = sized(2, 2), affine = sized(3, 3), size = sized(4, 2);
  m.xc = center[0];
  m.yc = center[1];
  m.c = affine[0];
  m.d = affine[1];
  m.e = affine[2];
  m.height = static_cast<int>(size[0]);
  m.width = static_cast<int>(size[1]);
  if (std::abs(m.c - m.d * m.e) < 1e-12) throw SpecError(path + ": the affine matrix is singular");
  if (m.pol[0] >= 0)
    throw SpecError(path + ": the direct polynomial's a0 = " + std::to_string(m.pol[0]) +
                    ": expected < 0 (the image center looking at the floor)");
  return m;
}

std::vector<RadialSample> ocamRadialSamples(const OcamModel& model, double height_m,
                                            double max_distance_m) {
  if (!(height_m > 0)) throw std::invalid_argument("viewpoint height must be > 0");
  const Eigen::Vector2d center(model.yc, model.xc);
  const double max_r = std::min(
      {center.x(), center.y(), model.width - 1 - center.x(), model.height - 1 - center.y()});
  std::vector<RadialSample> out;
  for (int k = 0; k < 16; ++k) {
    const Eigen::Vector2d dir(std::cos(k * M_PI / 8), std::sin(k * M_PI / 8));
    for (double r = 0.0; r <= max_r; r += 0.5) {
      const Eigen::Vector3d ray = model.ray(center + r * dir);
      if (ray.z() >= 0) break;  // at or above the horizon
      const double distance = height_m * std::hypot(ray.x(), ray.y()) / -ray.z();
      if (distance > max_distance_m) break;
      out.push_back({r, distance});
    }
  }
  return out;
}

cv::Mat readMaskPng(const std::string& path, cv::Size size) {
  const cv::Mat mask = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (mask.empty()) throw std::runtime_error(path + ": cannot read the mask (a PNG expected)");
  if (mask.size() != size)
    throw std::runtime_error(path + ": the mask is " + std::to_string(mask.cols) + "x" +
                             std::to_string(mask.rows) + ", the images " +
                             std::to_string(size.width) + "x" + std::to_string(size.height));
  return mask;
}

cv::Mat calibrationSearchMask(const RadialCalibration& calibration, cv::Size size, double rim_px,
                              double inner_px, const std::string& extra_mask_path) {
  cv::Mat mask = searchMask(calibration, size, rim_px, inner_px);
  for (const std::string& path : {calibration.maskPath(), extra_mask_path}) {
    if (!path.empty()) mask &= readMaskPng(path, size);
  }
  return mask;
}

StaticMask staticMask(const std::vector<cv::Mat>& frames, const Eigen::Vector2d& center_px,
                      double radius_px, int dark_below, int grow_px, bool static_edges) {
  if (frames.empty()) throw std::invalid_argument("static mask: no frames");
  cv::Mat brightest, always_edge;
  const EdgeDetector detector(CannyOptions{}, cv::Mat());
  const cv::Mat within_a_pixel = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  StaticMask out;
  out.edges_used = static_edges && frames.size() >= 3;
  for (const cv::Mat& f : frames) {
    if (f.size() != frames.front().size())
      throw std::invalid_argument("static mask: the frames differ in size");
    cv::Mat grey = f;
    if (f.channels() == 3) cv::cvtColor(f, grey, cv::COLOR_BGR2GRAY);
    brightest = brightest.empty() ? grey : cv::max(brightest, grey);
    if (!out.edges_used) continue;
    cv::Mat near_edge;
    cv::dilate(detector.detect(f).edges, near_edge, within_a_pixel);
    always_edge = always_edge.empty() ? near_edge : (always_edge & near_edge);
  }
  // Hidden: dark in every frame, an edge in every frame, or outside the mirror.
  cv::Mat hidden = brightest < dark_below;
  out.dark_px = cv::countNonZero(hidden);
  if (out.edges_used) {
    out.edge_px = cv::countNonZero(always_edge & ~hidden);
    hidden |= always_edge;
  }
  cv::Mat outside(hidden.size(), CV_8U, cv::Scalar(255));
  cv::circle(
      outside,
      {static_cast<int>(std::lround(center_px.x())), static_cast<int>(std::lround(center_px.y()))},
      static_cast<int>(std::lround(radius_px)), cv::Scalar(0), cv::FILLED);
  hidden |= outside;
  if (grow_px > 0) {
    cv::dilate(hidden, hidden,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * grow_px + 1, 2 * grow_px + 1}));
  }
  out.mask = hidden == 0;
  return out;
}

}  // namespace omnipitch

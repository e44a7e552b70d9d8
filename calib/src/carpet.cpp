#include "omnipitch/calib/carpet.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "omnipitch/common/json_reader.hpp"

namespace omnipitch {

std::vector<RadialSample> ringsFromCarpet(const cv::Mat& grey, const Eigen::Vector2d& center_px,
                                          const std::vector<double>& rings_m,
                                          const std::string& source) {
  if (grey.type() != CV_8U) throw InputError("carpet image must be 8-bit grey");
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

}  // namespace omnipitch

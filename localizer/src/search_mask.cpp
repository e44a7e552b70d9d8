#include "omnipitch/localizer/search_mask.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "omnipitch/common/error.hpp"
#include "omnipitch/localizer/image_file.hpp"
#include "omnipitch/localizer/localizer.hpp"

namespace omnipitch {

cv::Mat readMaskPng(const std::string& path, cv::Size size) {
  const cv::Mat mask = readImageFile(path, ImageColor::kGrey, "mask");
  if (mask.size() != size)
    throw InputError(path + ": the mask is " + std::to_string(mask.cols) + "x" +
                     std::to_string(mask.rows) + ", the images " + std::to_string(size.width) +
                     "x" + std::to_string(size.height));
  return mask;
}

cv::Mat calibrationSearchMask(const RadialCalibration& calibration, cv::Size size, double rim_px,
                              std::optional<double> body_radius_m,
                              const std::string& extra_mask_path) {
  // A calibration that carries its mask has the robot's body in it (`calib mask`): the
  // annulus then starts at the calibration's smallest radius, not at a default body, which
  // on a small field can hide its whole 0.6 m circle.
  const double body_m =
      body_radius_m.value_or(calibration.maskPath().empty() ? kDefaultBodyRadiusM : 0.0);
  cv::Mat mask = searchMask(calibration, size, rim_px, body_m);
  for (const std::string& path : {calibration.maskPath(), extra_mask_path}) {
    if (!path.empty()) mask &= readMaskPng(path, size);
  }
  return mask;
}

StaticMask staticMask(const std::vector<cv::Mat>& frames, const Eigen::Vector2d& center_px,
                      double radius_px, int dark_below, int grow_px, bool static_edges) {
  if (frames.empty()) throw InputError("static mask: no frames");
  cv::Mat brightest, always_edge;
  const EdgeDetector detector(CannyOptions{}, cv::Mat());
  const cv::Mat within_a_pixel = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  StaticMask out;
  out.edges_used = static_edges && frames.size() >= 3;
  for (const cv::Mat& f : frames) {
    if (f.size() != frames.front().size())
      throw InputError("static mask: the frames differ in size");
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

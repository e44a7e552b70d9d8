#include "ground_truth.hpp"

#include <opencv2/core/utility.hpp>

#include <cmath>
#include <optional>

namespace omnipitch {

cv::Mat lineMask(const cv::Mat& sample_ids, int ss, std::uint16_t first_line,
                 std::uint16_t end_line) {
  const int width = sample_ids.cols / ss, height = sample_ids.rows / ss;
  cv::Mat mask = cv::Mat::zeros(height, width, CV_8U);
  // Rows in parallel: a pixel's row of samples writes only that pixel row.
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& rows) {
    for (int j = rows.start * ss; j < rows.end * ss; ++j) {
      const std::uint16_t* row = sample_ids.ptr<std::uint16_t>(j);
      std::uint8_t* out = mask.ptr<std::uint8_t>(j / ss);
      for (int i = 0; i < sample_ids.cols; ++i) {
        if (row[i] >= first_line && row[i] < end_line) out[i / ss] = 255;
      }
    }
  });
  return mask;
}

double circleVisibility(const cv::Mat& line_mask, const CameraModel& camera,
                        const Pose2& field_from_robot, double radius_m) {
  const Pose2 robot_from_field = field_from_robot.inverse();
  int seen = 0;
  for (int k = 0; k < kCircleVisibilityPoints; ++k) {
    const double phi = 2 * M_PI * (k + 0.5) / kCircleVisibilityPoints;
    const Eigen::Vector2d p = radius_m * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    const std::optional<Eigen::Vector2d> px = camera.floorToPixel(robot_from_field * p);
    if (!px) continue;
    const int u = static_cast<int>(std::lround(px->x())),
              v = static_cast<int>(std::lround(px->y()));
    if (u < 0 || v < 0 || u >= line_mask.cols || v >= line_mask.rows) continue;
    if (line_mask.at<std::uint8_t>(v, u) != 0) ++seen;
  }
  return static_cast<double>(seen) / kCircleVisibilityPoints;
}

}  // namespace omnipitch

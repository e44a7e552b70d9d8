#include "omnipitch/harness/localize_debug.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "omnipitch/field/field_polylines.hpp"
#include "omnipitch/report/plot.hpp"

namespace omnipitch {
namespace {

const cv::Scalar kKept(60, 220, 60), kRejected(40, 40, 230), kCandidate(0, 230, 255),
    kCenter(255, 0, 255), kField(170, 170, 170), kRobot(255, 120, 0), kModel(255, 200, 40);

cv::Point px(const Eigen::Vector2d& p) {
  return {int(std::lround(p.x())), int(std::lround(p.y()))};
}

}  // namespace

void writeLocalizationDebug(const std::string& dir, const std::string& stem, const cv::Mat& frame,
                            const Localization& r, const RadialCalibration& calibration,
                            const FieldModel& field) {
  // The omni frame with what each stage found, and over the segments the field model at
  // the estimated pose seen through the calibration (where it holds): where the model's
  // lines miss the frame's, the pose or the calibration is off.
  cv::Mat omni = frame.clone();
  for (const auto& [h, why] : r.hough.rejected) {
    const ImageSegment& s = r.segments.segments[static_cast<std::size_t>(h.floor.image_segment)];
    cv::line(omni, px(s.a_px), px(s.b_px), kRejected, 1, cv::LINE_AA);
  }
  for (const HoughSegment& h : r.hough.kept) {
    const ImageSegment& s = r.segments.segments[static_cast<std::size_t>(h.floor.image_segment)];
    cv::line(omni, px(s.a_px), px(s.b_px), kKept, 2, cv::LINE_AA);
  }
  if (r.estimate.ok) {
    const Pose2 robot_from_field = r.estimate.field_from_robot.inverse();
    for (const std::vector<Eigen::Vector2d>& line : fieldPolylines(field, 0.05)) {
      std::optional<Eigen::Vector2d> last;
      for (const Eigen::Vector2d& p : line) {
        const std::optional<Eigen::Vector2d> q = calibration.floorToPixel(robot_from_field * p);
        if (q && last) cv::line(omni, px(*last), px(*q), kModel, 1, cv::LINE_8);
        if (q && line.size() == 1) cv::circle(omni, px(*q), 2, kModel, cv::FILLED, cv::LINE_AA);
        last = q;
      }
    }
  }
  for (const Eigen::Vector2d& c : r.circle.candidates) {
    if (const auto p = calibration.floorToPixel(c))
      cv::circle(omni, px(*p), 2, kCandidate, -1, cv::LINE_AA);
  }
  if (r.circle.ok) {
    if (const auto p = calibration.floorToPixel(r.circle.center_m)) {
      cv::drawMarker(omni, px(*p), kCenter, cv::MARKER_CROSS, 18, 2, cv::LINE_AA);
    }
  }
  cv::putText(
      omni,
      r.estimate.ok ? "pose found" : std::string("no pose: ") + poseFailureText(r.estimate.failure),
      {12, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.8, r.estimate.ok ? kKept : kRejected, 2, cv::LINE_AA);

  // The field from above, at the estimated pose (field frame), else in the robot frame.
  const FieldSpec& f = field.spec();
  const double half_x = f.length_m / 2 + f.border_m, half_y = f.width_m / 2 + f.border_m;
  const double scale = std::min(1200.0 / (2 * half_x), 800.0 / (2 * half_y));  // pixels per metre
  cv::Mat top(int(2 * half_y * scale), int(2 * half_x * scale), CV_8UC3, cv::Scalar(40, 90, 40));
  // Map: +x right, +y up (a map, not the mirrored omni view).
  const auto map = [&](const Eigen::Vector2d& p) {
    return cv::Point(int(std::lround((p.x() + half_x) * scale)),
                     int(std::lround((half_y - p.y()) * scale)));
  };
  drawFieldLines(top, field, map, kField);
  const Pose2 field_from_robot = r.estimate.ok ? r.estimate.field_from_robot : Pose2();
  for (const auto& [h, why] : r.hough.rejected) {
    cv::line(top, map(field_from_robot * h.floor.a_m), map(field_from_robot * h.floor.b_m),
             kRejected, 1, cv::LINE_AA);
  }
  for (const HoughSegment& h : r.hough.kept) {
    cv::line(top, map(field_from_robot * h.floor.a_m), map(field_from_robot * h.floor.b_m), kKept,
             2, cv::LINE_AA);
  }
  const Eigen::Vector2d nose = field_from_robot * Eigen::Vector2d(0.6, 0.0);
  cv::arrowedLine(top, map(field_from_robot.t), map(nose), kRobot, 3, cv::LINE_AA, 0, 0.3);
  cv::putText(
      top,
      r.estimate.ok ? "estimated pose (the twin is the point reflection)" : "robot frame: no pose",
      {12, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);

  std::filesystem::create_directories(dir);
  writePng((std::filesystem::path(dir) / (stem + "_omni.png")).string(), omni);
  writePng((std::filesystem::path(dir) / (stem + "_top.png")).string(), top);
}

}  // namespace omnipitch

#pragma once
// Private to the renderer: a frame's ground truth from what its samples show (each
// sample's surface id, after occlusion), on the CPU, so that the tests check it without
// a GL context.

#include <opencv2/core.hpp>

#include <cstdint>

#include "omnipitch/field/pose2.hpp"
#include "omnipitch/mirror/camera_model.hpp"

namespace omnipitch {

/// The line mask of a frame of `sample_ids` (CV_16U, `ss` x `ss` samples a pixel): 255
/// where any of a pixel's samples shows a field line (an id in [first_line, end_line)).
cv::Mat lineMask(const cv::Mat& sample_ids, int ss, std::uint16_t first_line,
                 std::uint16_t end_line);

/// Points along the center circle's centerline that visibility is counted at.
constexpr int kCircleVisibilityPoints = 720;

/// The share of kCircleVisibilityPoints points along the centerline of the center circle
/// (radius `radius_m` about the center spot) whose pixel, seen by `camera` from
/// `field_from_robot`, is in `line_mask` (lineMask's). Any line's paint counts, not the
/// circle's only: a sample shows one element, so where the halfway line crosses the circle
/// the crossing's samples show one of the two, and the circle is seen there all the same.
/// Off a crossing the paint in a circle point's pixel is the circle's.
double circleVisibility(const cv::Mat& line_mask, const CameraModel& camera,
                        const Pose2& field_from_robot, double radius_m);

}  // namespace omnipitch

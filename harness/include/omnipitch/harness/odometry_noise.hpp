#pragma once
// The odometry's noise as the tracker models it, fitted to a recorded sequence with truth
// (render's truth.csv and odometry.csv, or a team's own logs of the two): the values of
// TrackerOptions' odometry_* fields that make the wheels' errors on that sequence likely.

#include <optional>
#include <string>
#include <vector>

#include "omnipitch/field/pose2.hpp"

namespace omnipitch {

/// The tracker's model (tracker.hpp): per frame, a translation error of standard deviation
/// max(floor_m, sigma_m_per_m * distance) on each axis and a rotation error of
/// max(floor_rad, sigma_rad_per_rad * turn + sigma_rad_per_m * distance). The fit is the
/// maximum likelihood of the frames' errors under the smooth form of that model
/// (sqrt(floor^2 + (...)^2) for the max), by a search of the parameters on a log grid
/// refined twice. The systematic errors come first and out: the scale of the reported
/// motion along the robot's x and y and the heading's drift per metre, which the tracker
/// estimates itself (TrackerOptions::odometry_scale_sigma); the noise is what is left.
struct OdometryNoiseFit {
  int frames = 0;  // frames with a reading and a true motion
  double sigma_m_per_m = 0, sigma_rad_per_rad = 0, sigma_rad_per_m = 0;
  double floor_m = 0, floor_rad = 0;
  // Systematic (least squares): the reported motion over the true one along x and y (1.1:
  // the wheels say 10 % too far) and the heading's drift per metre reported.
  double scale_x = 1, scale_y = 1, drift_rad_per_m = 0;
};

/// `truth`: the true pose of each frame; `odometry`: each frame's reading (the motion since
/// the previous frame in its robot frame), none for frame 0 and where there was none.
/// Throws InputError when the two differ in length or fewer than 10 frames have both.
OdometryNoiseFit fitOdometryNoise(const std::vector<Pose2>& truth,
                                  const std::vector<std::optional<Pose2>>& odometry);

/// render's truth.csv: columns frame (0, 1, ... in order), x_m, y_m, theta_deg. Throws
/// InputError naming the file and the line.
std::vector<Pose2> readTruthCsv(const std::string& path);

}  // namespace omnipitch

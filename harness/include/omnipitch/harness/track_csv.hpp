#pragma once
// What a robot's other sensors said, frame by frame, as CSV files for `omnipitch track`.
//
// Each file has a header line, then one row per frame in order, frames 0 .. N-1 with N the
// number of frames tracked: a frame missing, repeated or out of order, a count that
// differs, a cell that is not a number (NaN and infinities included) is an error naming
// the file, the line and the column. An empty row (the frame column alone) says the
// sensor had nothing that frame.
//   odometry.csv  frame,dx_m,dy_m,dtheta_deg: the motion since the previous frame in the
//                 robot frame of the previous frame (frame 0's is ignored)
//   heading.csv   frame,theta_deg,sigma_deg: an absolute heading and its standard deviation

#include <optional>
#include <string>
#include <vector>

#include "omnipitch/field/pose2.hpp"
#include "omnipitch/tracker/tracker.hpp"

namespace omnipitch {

/// The files' text: one row per frame; frame 0's odometry row is the frame alone.
std::string odometryCsv(const std::vector<Pose2>& motions);
std::string headingCsv(const std::vector<double>& theta_rad, double sigma_rad);

/// The most a robot moves between two frames: 10 m (an MSL robot's 5 m/s at 2 frames/s),
/// and a whole turn.
constexpr double kMaxOdometryStepM = 10.0;
constexpr double kMaxOdometryTurnDeg = 360.0;

/// Throws InputError naming the file, the line and the column: a bad number, or a step
/// beyond kMaxOdometryStepM / kMaxOdometryTurnDeg; a heading beyond +-360 degrees or a
/// sigma outside (0, 180] degrees.
std::vector<std::optional<Pose2>> readOdometryCsv(const std::string& path, int frames);
std::vector<std::optional<HeadingReading>> readHeadingCsv(const std::string& path, int frames);

}  // namespace omnipitch

#pragma once
// Pose lists as CSV: a header line `x_m,y_m,theta_deg`, then one pose per line
// (field_from_robot, degrees).

#include <string>
#include <vector>

#include "omnipitch/field/pose2.hpp"

namespace omnipitch {

/// Throws InputError naming the file and the line that is wrong.
std::vector<Pose2> readPoseCsv(const std::string& path);

/// Parses "X,Y,THETA_DEG"; throws InputError naming `what` when malformed.
Pose2 parsePoseTriple(const std::string& text, const std::string& what);

}  // namespace omnipitch

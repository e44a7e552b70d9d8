#include "omnipitch/harness/pose_csv.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "omnipitch/common/csv.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/units.hpp"

namespace omnipitch {

Pose2 parsePoseTriple(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  double v[3];
  char comma1 = 0, comma2 = 0;
  std::string rest;
  if (!(in >> v[0] >> comma1 >> v[1] >> comma2 >> v[2]) || comma1 != ',' || comma2 != ',' ||
      (in >> rest) || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
    throw InputError(what + ": expected X,Y,THETA_DEG (metres, metres, degrees), got '" + text +
                     "'");
  }
  if (!(std::abs(v[2]) <= 360))
    throw InputError(what + ": '" + text + "': expected a heading of -360 .. 360 degrees");
  return Pose2(v[0], v[1], v[2] * kRadPerDeg);
}

std::vector<Pose2> readPoseCsv(const std::string& path) {
  std::ifstream in = openInputFile(path);
  std::string line;
  if (!std::getline(in, line))
    throw InputError(path + ": empty file, expected the header x_m,y_m,theta_deg");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  dropByteOrderMark(line);
  if (line != "x_m,y_m,theta_deg") {
    throw InputError(path + ": line 1: expected the header x_m,y_m,theta_deg, got '" + line + "'");
  }
  std::vector<Pose2> poses;
  for (int n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    poses.push_back(parsePoseTriple(line, path + ": line " + std::to_string(n)));
  }
  if (poses.empty()) throw InputError(path + ": no poses after the header");
  return poses;
}

}  // namespace omnipitch

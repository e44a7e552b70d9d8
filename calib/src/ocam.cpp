#include "omnipitch/calib/ocam.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"

namespace omnipitch {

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
  std::ifstream in = openInputFile(path);
  // The data lines in the toolbox's order, comments (#) and blank lines skipped.
  std::vector<std::vector<double>> lines;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    std::vector<double> v;
    for (std::string word; s >> word;) {
      const std::optional<double> x = parseNumber(word);
      if (!x) throw SpecError(path + ": line " + std::to_string(n) + ": expected numbers");
      v.push_back(*x);
    }
    lines.push_back(v);
  }
  const char* what[] = {"the direct polynomial", "the inverse polynomial",
                        "the center (row, column)", "the affine parameters c, d, e",
                        "the image size (height, width)"};
  if (lines.size() < 5)
    throw SpecError(path + ": " + what[lines.size()] + " is missing (expected 5 data lines)");
  const auto counted = [&](std::size_t i) {
    const std::vector<double>& v = lines[i];
    // The count compared as a number: a count of 1e19 is no size_t (found by fuzzing).
    if (v.size() < 2 || v[0] != static_cast<double>(v.size() - 1))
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
  for (const double side : size) {
    if (!(side >= 1 && side <= kMaxImageSidePx && side == std::floor(side))) {
      std::ostringstream msg;
      msg << path << ": the image size (height, width): expected whole pixel counts 1 .. "
          << kMaxImageSidePx << ", got " << side;
      throw SpecError(msg.str());
    }
  }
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
  if (!(height_m > 0)) throw InputError("viewpoint height must be > 0");
  const Eigen::Vector2d center = model.centerPx();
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

CalibrationFit ocamCalibration(const OcamModel& model, double height_m, int degree,
                               double max_distance_m) {
  CalibrationFit fit = fitRadialCalibration(ocamRadialSamples(model, height_m, max_distance_m),
                                            degree, model.centerPx());
  fit.calibration.setImageSize(Eigen::Vector2i(model.width, model.height));
  return fit;
}

}  // namespace omnipitch

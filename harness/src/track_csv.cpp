#include "omnipitch/harness/track_csv.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace omnipitch {
namespace {

// The rows of a per-frame CSV with the header frame,<columns>: per frame its numbers, or
// nullopt for an empty row.
std::vector<std::optional<std::vector<double>>> readFrameRows(
    const std::string& path, const std::vector<std::string>& columns, int frames) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::string header = "frame";
  for (const std::string& c : columns) header += "," + c;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file, expected " + header);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != header)
    throw std::runtime_error(path + ": line 1: expected the header " + header + ", got '" + line +
                             "'");
  std::vector<std::optional<std::vector<double>>> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = path + ": line " + std::to_string(n);
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    const auto number = [&](std::size_t i, const std::string& name) {
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(cells[i], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (cells[i].empty() || used != cells[i].size() || !std::isfinite(v))
        throw std::runtime_error(where + ": column " + name + ": expected a number, got '" +
                                 cells[i] + "'");
      return v;
    };
    const double frame = number(0, "frame");
    if (frame != static_cast<double>(rows.size()))
      throw std::runtime_error(where + ": frame " + cells[0] + " where frame " +
                               std::to_string(rows.size()) +
                               " was expected (one row per frame, in order)");
    if (static_cast<int>(rows.size()) >= frames)
      throw std::runtime_error(where + ": more rows than the " + std::to_string(frames) +
                               " frames given");
    if (cells.size() == 1) {
      rows.emplace_back(std::nullopt);
      continue;
    }
    if (cells.size() != columns.size() + 1)
      throw std::runtime_error(where + ": expected " + std::to_string(columns.size() + 1) +
                               " cells (" + header + ") or the frame alone, got " +
                               std::to_string(cells.size()));
    std::vector<double> values;
    for (std::size_t i = 0; i < columns.size(); ++i) values.push_back(number(i + 1, columns[i]));
    rows.emplace_back(std::move(values));
  }
  if (static_cast<int>(rows.size()) != frames)
    throw std::runtime_error(path + ": " + std::to_string(rows.size()) + " rows for the " +
                             std::to_string(frames) + " frames given (one row per frame)");
  return rows;
}

}  // namespace

std::string odometryCsv(const std::vector<Pose2>& motions) {
  std::string out = "frame,dx_m,dy_m,dtheta_deg\n";
  for (std::size_t i = 0; i < motions.size(); ++i) {
    out += i == 0 ? "0\n"
                  : fmt::format("{},{:.6f},{:.6f},{:.6f}\n", i, motions[i].x(), motions[i].y(),
                                motions[i].theta * 180 / M_PI);
  }
  return out;
}

std::string headingCsv(const std::vector<double>& theta_rad, double sigma_rad) {
  std::string out = "frame,theta_deg,sigma_deg\n";
  for (std::size_t i = 0; i < theta_rad.size(); ++i)
    out += fmt::format("{},{:.6f},{:.6f}\n", i, theta_rad[i] * 180 / M_PI, sigma_rad * 180 / M_PI);
  return out;
}

std::vector<std::optional<Pose2>> readOdometryCsv(const std::string& path, int frames) {
  std::vector<std::optional<Pose2>> out;
  for (const auto& row : readFrameRows(path, {"dx_m", "dy_m", "dtheta_deg"}, frames)) {
    out.push_back(row ? std::optional<Pose2>(Pose2((*row)[0], (*row)[1], (*row)[2] * M_PI / 180))
                      : std::nullopt);
  }
  return out;
}

std::vector<std::optional<HeadingReading>> readHeadingCsv(const std::string& path, int frames) {
  std::vector<std::optional<HeadingReading>> out;
  int line = 2;
  for (const auto& row : readFrameRows(path, {"theta_deg", "sigma_deg"}, frames)) {
    if (row && !((*row)[1] > 0))
      throw std::runtime_error(path + ": line " + std::to_string(line) +
                               ": column sigma_deg: expected > 0");
    out.push_back(row ? std::optional<HeadingReading>(
                            HeadingReading{(*row)[0] * M_PI / 180, (*row)[1] * M_PI / 180})
                      : std::nullopt);
    ++line;
  }
  return out;
}

}  // namespace omnipitch

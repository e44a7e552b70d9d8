#include "omnipitch/harness/track_csv.hpp"

#include <fmt/format.h>

#include <cmath>

#include "omnipitch/common/csv.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/units.hpp"

namespace omnipitch {
namespace {

// A row of a per-frame CSV: its line, and its numbers or nullopt for the frame alone.
struct FrameRow {
  int line = 0;
  std::optional<std::vector<double>> values;
};

// The rows of a per-frame CSV with the header frame,<columns>, one per frame in order.
std::vector<FrameRow> readFrameRows(const std::string& path,
                                    const std::vector<std::string>& columns, int frames) {
  const CsvFile f = readCsv(path);
  std::vector<std::string> header = {"frame"};
  header.insert(header.end(), columns.begin(), columns.end());
  std::string header_text = "frame";
  for (const std::string& c : columns) header_text += "," + c;
  if (f.header != header) throw InputError(path + ": line 1: expected the header " + header_text);
  std::vector<FrameRow> rows;
  for (const auto& [line, cells] : f.rows) {
    const double frame = f.number(line, cells[0], "frame");
    if (frame != static_cast<double>(rows.size()))
      throw InputError(f.where(line) + ": frame " + cells[0] + " where frame " +
                       std::to_string(rows.size()) + " was expected (one row per frame, in order)");
    if (static_cast<int>(rows.size()) >= frames)
      throw InputError(f.where(line) + ": more rows than the " + std::to_string(frames) +
                       " frames given");
    if (cells.size() == 1) {
      rows.push_back({line, std::nullopt});
      continue;
    }
    if (cells.size() != header.size())
      throw InputError(f.where(line) + ": expected " + std::to_string(header.size()) + " cells (" +
                       header_text + ") or the frame alone, got " + std::to_string(cells.size()));
    std::vector<double> values;
    for (std::size_t i = 0; i < columns.size(); ++i)
      values.push_back(f.number(line, cells[i + 1], columns[i]));
    rows.push_back({line, std::move(values)});
  }
  if (static_cast<int>(rows.size()) != frames)
    throw InputError(path + ": " + std::to_string(rows.size()) + " rows for the " +
                     std::to_string(frames) + " frames given (one row per frame)");
  return rows;
}

}  // namespace

std::string odometryCsv(const std::vector<Pose2>& motions) {
  std::string out = "frame,dx_m,dy_m,dtheta_deg\n";
  for (std::size_t i = 0; i < motions.size(); ++i) {
    out += i == 0 ? "0\n"
                  : fmt::format("{},{:.6f},{:.6f},{:.6f}\n", i, motions[i].x(), motions[i].y(),
                                motions[i].theta * kDegPerRad);
  }
  return out;
}

std::string headingCsv(const std::vector<double>& theta_rad, double sigma_rad) {
  std::string out = "frame,theta_deg,sigma_deg\n";
  for (std::size_t i = 0; i < theta_rad.size(); ++i)
    out += fmt::format("{},{:.6f},{:.6f}\n", i, theta_rad[i] * kDegPerRad, sigma_rad * kDegPerRad);
  return out;
}

std::vector<std::optional<Pose2>> readOdometryCsv(const std::string& path, int frames) {
  std::vector<std::optional<Pose2>> out;
  for (const FrameRow& row : readFrameRows(path, {"dx_m", "dy_m", "dtheta_deg"}, frames)) {
    const auto& v = row.values;
    const auto beyond = [&](const char* column, double value, double limit, const char* why) {
      if (std::abs(value) > limit) {
        throw InputError(path + ": line " + std::to_string(row.line) + ": column " + column + ": " +
                         fmt::format("{:g}", value) + ", expected -" + fmt::format("{:g}", limit) +
                         " .. " + fmt::format("{:g}", limit) + " (" + why + ")");
      }
    };
    if (v) {
      beyond("dx_m", (*v)[0], kMaxOdometryStepM, "a robot moves at most 10 m between frames");
      beyond("dy_m", (*v)[1], kMaxOdometryStepM, "a robot moves at most 10 m between frames");
      beyond("dtheta_deg", (*v)[2], kMaxOdometryTurnDeg, "at most a whole turn between frames");
    }
    out.push_back(v ? std::optional<Pose2>(Pose2((*v)[0], (*v)[1], (*v)[2] * kRadPerDeg))
                    : std::nullopt);
  }
  return out;
}

std::vector<std::optional<HeadingReading>> readHeadingCsv(const std::string& path, int frames) {
  std::vector<std::optional<HeadingReading>> out;
  for (const FrameRow& row : readFrameRows(path, {"theta_deg", "sigma_deg"}, frames)) {
    const auto& v = row.values;
    if (v && !((*v)[1] > 0 && (*v)[1] <= 180))
      throw InputError(path + ": line " + std::to_string(row.line) +
                       ": column sigma_deg: expected > 0 .. 180 degrees");
    if (v && !(std::abs((*v)[0]) <= 360))
      throw InputError(path + ": line " + std::to_string(row.line) +
                       ": column theta_deg: expected -360 .. 360 degrees");
    out.push_back(v ? std::optional<HeadingReading>(
                          HeadingReading{(*v)[0] * kRadPerDeg, (*v)[1] * kRadPerDeg})
                    : std::nullopt);
  }
  return out;
}

}  // namespace omnipitch

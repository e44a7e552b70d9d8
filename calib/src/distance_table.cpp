#include "omnipitch/calib/distance_table.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "omnipitch/common/csv.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"

namespace omnipitch {

std::vector<RadialSample> readRadialSamplesCsv(const std::string& path) {
  const CsvFile f = readCsv(path);
  if (f.header.size() < 2 || f.header[0] != "radius_px" || f.header[1] != "distance_m")
    throw SpecError(path + ": line 1: expected the header radius_px,distance_m");
  std::vector<RadialSample> out;
  for (const CsvFile::Row& row : f.rows) {
    const std::optional<double> radius_px = parseNumber(row.cells[0]);
    const std::optional<double> distance_m =
        row.cells.size() < 2 ? std::nullopt : parseNumber(row.cells[1]);
    if (!radius_px || !distance_m || *radius_px < 0 || *distance_m < 0)
      throw SpecError(f.where(row.line) + ": expected radius_px,distance_m (numbers >= 0), got '" +
                      row.cells[0] + (row.cells.size() < 2 ? "" : "," + row.cells[1]) + "'");
    out.push_back({*radius_px, *distance_m});
  }
  if (out.empty()) throw SpecError(path + ": no samples");
  return out;
}

std::vector<RadialSample> readDistanceTable(const std::string& path,
                                            std::optional<Eigen::Vector2d> origin_px,
                                            const Eigen::Vector2d& center_px, double unit_m,
                                            double max_distance_m) {
  return radialSamples(readDistanceTablePixels(path, origin_px, center_px, unit_m, max_distance_m),
                       center_px);
}

std::vector<PixelSample> readDistanceTablePixels(const std::string& path,
                                                 std::optional<Eigen::Vector2d> origin_px,
                                                 const Eigen::Vector2d& center_px, double unit_m,
                                                 double max_distance_m) {
  std::ifstream in = openInputFile(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::vector<double> row;
    for (std::string cell; s >> cell;) {
      double v = std::numeric_limits<double>::infinity();
      // inf: no floor there; nan: none either (the center pixel, where a table's distance
      // formula divides by zero).
      if (cell != "inf" && cell != "nan" && cell != "-nan") {
        const std::optional<double> parsed = parseNumber(cell);
        v = parsed.value_or(-1.0);
        if (!(v >= 0))
          throw SpecError(path + ": line " + std::to_string(rows.size() + 1) + ", column " +
                          std::to_string(row.size() + 1) +
                          ": expected a distance >= 0, inf or nan, got '" + cell + "'");
      }
      row.push_back(v);
    }
    if (!rows.empty() && row.size() != rows.front().size())
      throw SpecError(path + ": line " + std::to_string(rows.size() + 1) + " has " +
                      std::to_string(row.size()) + " numbers, line 1 has " +
                      std::to_string(rows.front().size()));
    rows.push_back(std::move(row));
  }
  if (rows.empty() || rows.front().empty()) throw SpecError(path + ": an empty table");
  const Eigen::Vector2d origin =
      origin_px.value_or(center_px - Eigen::Vector2d(static_cast<double>(rows.front().size() / 2),
                                                     static_cast<double>(rows.size() / 2)));
  std::vector<PixelSample> out;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      const double d = rows[r][c] * unit_m;
      if (!std::isfinite(d) || d > max_distance_m) continue;
      out.push_back({origin + Eigen::Vector2d(static_cast<double>(c), static_cast<double>(r)), d});
    }
  }
  if (out.empty())
    throw SpecError(path + ": no finite distance within " + std::to_string(max_distance_m) + " m");
  return out;
}

}  // namespace omnipitch

#include "omnipitch/harness/score_estimates.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "omnipitch/common/csv.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/units.hpp"

namespace omnipitch {
namespace {

int wholeNumber(const CsvFile& f, int line, const std::string& cell, const std::string& column) {
  const double v = f.number(line, cell, column);
  if (v < 0 || v > 1e9 || v != std::floor(v))
    throw InputError(f.path + ": line " + std::to_string(line) + ": column " + column +
                     ": expected a frame index, got '" + cell + "'");
  return static_cast<int>(v);
}

// The rows of `f`, each with as many cells as the header.
void requireFullRows(const CsvFile& f) {
  for (const CsvFile::Row& r : f.rows) {
    if (r.cells.size() != f.header.size())
      throw InputError(f.where(r.line) + ": " + std::to_string(r.cells.size()) +
                       " cells, the header has " + std::to_string(f.header.size()));
  }
}

// The frame index at the end of an image file's stem (frame_000123.png: 123).
// The frame index an image's name ends in (frame_000012.png: 12), if it ends in one.
std::optional<int> indexInName(const std::string& image) {
  const std::string stem = std::filesystem::path(image).stem().string();
  const std::size_t digits = stem.find_last_not_of("0123456789");
  const std::string tail = digits == std::string::npos ? stem : stem.substr(digits + 1);
  if (tail.empty() || tail.size() > 9) return std::nullopt;
  return std::stoi(tail);
}

int frameOfImage(const CsvFile& f, int line, const std::string& image) {
  const std::optional<int> index = indexInName(image);
  if (!index)
    throw InputError(f.path + ": line " + std::to_string(line) + ": image '" + image +
                     "': its name does not end in a frame index");
  return *index;
}

}  // namespace

EvalResult scoreEstimates(const ScoreOptions& options) {
  const CsvFile truth = readCsv(options.truth_csv);
  const CsvFile est = readCsv(options.estimates_csv);
  requireFullRows(truth);
  requireFullRows(est);
  EvalResult result;
  result.mode = "score";
  result.unfolded = !options.folded;
  result.right = options.right;
  result.scene_path = options.estimates_csv;
  result.scene_name = std::filesystem::path(options.estimates_csv).stem().string();
  result.canny_device = "-";

  std::map<int, std::size_t> by_frame;  // truth frame -> record
  const std::size_t tf = truth.column("frame"), tx = truth.column("x_m"), ty = truth.column("y_m"),
                    tt = truth.column("theta_deg");
  const auto tv = truth.columns.find("circle_visible");
  for (const auto& [line, cells] : truth.rows) {
    FrameRecord r;
    r.frame = wholeNumber(truth, line, cells[tf], "frame");
    r.truth = Pose2(truth.number(line, cells[tx], "x_m"), truth.number(line, cells[ty], "y_m"),
                    truth.number(line, cells[tt], "theta_deg") * kRadPerDeg);
    if (tv != truth.columns.end())
      r.circle_visible = truth.number(line, cells[tv->second], "circle_visible");
    r.true_center_m = r.truth.inverse() * Eigen::Vector2d::Zero();
    if (!by_frame.emplace(r.frame, result.records.size()).second)
      throw InputError(truth.path + ": line " + std::to_string(line) + ": frame " +
                       std::to_string(r.frame) + " is there twice");
    result.records.push_back(r);
  }
  if (result.records.empty()) throw InputError(truth.path + ": no frames after the header");

  const bool has_frame = est.columns.count("frame") > 0;
  if (!has_frame && est.columns.count("image") == 0)
    throw InputError(est.path + ": line 1: the header has neither a frame nor an image column");
  const std::size_t ex = est.column("x_m"), ey = est.column("y_m"), et = est.column("theta_deg");
  std::map<int, int> seen;  // frame -> line
  for (const auto& [line, cells] : est.rows) {
    const int frame = has_frame ? wholeNumber(est, line, cells[est.column("frame")], "frame")
                                : frameOfImage(est, line, cells[est.column("image")]);
    // Both columns: an image whose name holds another index than the frame is a mix-up.
    if (has_frame && est.columns.count("image") > 0) {
      const std::string& image = cells[est.column("image")];
      const std::optional<int> index = indexInName(image);
      if (index && *index != frame)
        throw InputError(est.path + ": line " + std::to_string(line) + ": frame " +
                         std::to_string(frame) + " but image '" + image + "' (frame " +
                         std::to_string(*index) + "): the columns disagree");
    }
    const auto it = by_frame.find(frame);
    if (it == by_frame.end())
      throw InputError(est.path + ": line " + std::to_string(line) + ": frame " +
                       std::to_string(frame) + " is not in " + truth.path);
    if (!seen.emplace(frame, line).second)
      throw InputError(est.path + ": line " + std::to_string(line) + ": frame " +
                       std::to_string(frame) + " again (first on line " +
                       std::to_string(seen[frame]) + ")");
    FrameRecord& r = result.records[it->second];
    if (cells[ex].empty()) continue;  // no pose
    r.ok = true;
    r.estimate = Pose2(est.number(line, cells[ex], "x_m"), est.number(line, cells[ey], "y_m"),
                       est.number(line, cells[et], "theta_deg") * kRadPerDeg);
    r.twin = r.estimate.centerTwin();
    r.estimated_center_m = r.estimate.inverse() * Eigen::Vector2d::Zero();
    // track's column: a pose whose half the tracker does not know counts neither right nor
    // wrong.
    if (const auto half = est.columns.find("half"); half != est.columns.end()) {
      const std::string& h = cells[half->second];
      if (h != "known" && h != "unknown")
        throw InputError(est.path + ": line " + std::to_string(line) + ": column half: '" + h +
                         "', expected known or unknown");
      r.half_known = h == "known";
    }
  }
  for (FrameRecord& r : result.records)
    r.score = scoreFrame(r.truth, r.ok ? std::optional<Pose2>(r.estimate) : std::nullopt);
  summarizeRecords(&result);
  return result;
}

}  // namespace omnipitch

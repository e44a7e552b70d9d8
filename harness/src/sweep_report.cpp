#include "omnipitch/harness/sweep.hpp"

#include <fmt/format.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

#include "omnipitch/common/file_io.hpp"
#include "omnipitch/report/plot.hpp"
#include "omnipitch/report/table.hpp"
#include "sweep_detail.hpp"

// What a sweep folder shows a person: sweep.csv, sweep.md and sweep.png, and the folder
// written whole.

namespace omnipitch {
namespace sweep_detail {

std::string number(double v) { return fmt::format("{:.6g}", v); }

// The indices of the sweep's points that belong to the folder's shard.
std::vector<int> shardIndices(const nlohmann::json& definition) {
  const int index = definition["shard"]["index"].get<int>();
  const int count = definition["shard"]["count"].get<int>();
  std::vector<int> mine;
  for (int i = index; i < definition["points"].get<int>(); i += count) mine.push_back(i);
  return mine;
}

// "3, 7, 11" (at most ten, then how many more).
std::string indexList(const std::vector<int>& indices) {
  std::string text;
  for (std::size_t i = 0; i < indices.size() && i < 10; ++i)
    text += (i ? ", " : "") + std::to_string(indices[i]);
  if (indices.size() > 10) text += fmt::format(" and {} more", indices.size() - 10);
  return text;
}

}  // namespace sweep_detail

namespace {

namespace fs = std::filesystem;
using sweep_detail::indexList;
using sweep_detail::number;
using sweep_detail::shardIndices;
using sweep_detail::valueOf;

std::vector<std::string> paramNames(const nlohmann::json& definition) {
  std::vector<std::string> names;
  for (const auto& p : definition["params"]) names.push_back(p["path"].get<std::string>());
  return names;
}

// sweep.csv's table: the index, the parameters' values, the figures.
Table<SweepPointResult> csvTable(const nlohmann::json& definition) {
  using P = SweepPointResult;
  std::vector<Column<P>> columns = {{"index", [](const P& p) { return Cell::whole(p.index); }}};
  const std::vector<std::string> names = paramNames(definition);
  for (std::size_t i = 0; i < names.size(); ++i) {
    columns.push_back({names[i], [i](const P& p) { return Cell::text(number(p.values.at(i))); }});
  }
  for (const SweepColumn& c : sweepColumns())
    columns.push_back({c.name, [&c](const P& p) { return Cell(valueOf(p, c), c.decimals); }});
  return Table<P>(std::move(columns));
}

// "a / b" scaled, or "–" where there is none.
std::string pair(double a, double b, double scale, int decimals) {
  return std::isfinite(a)
             ? fmt::format("{:.{}f} / {:.{}f}", a * scale, decimals, b * scale, decimals)
             : std::string("–");
}

std::string orDash(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : std::string("–");
}

// Parameter i's value as tables and legends show it: the number, or for cameras.index the
// camera file's name.
std::string valueLabel(const nlohmann::json& definition, std::size_t i, double value) {
  if (definition["params"][i]["path"] == "cameras.index" && definition.contains("cameras")) {
    const auto k = static_cast<std::size_t>(std::lround(value));
    if (k < definition["cameras"].size())
      return fs::path(definition["cameras"][k].get<std::string>()).stem().string();
  }
  return number(value);
}

std::string pointLabel(const nlohmann::json& definition, const SweepPointResult& p) {
  std::string label;
  for (std::size_t i = 0; i < p.values.size(); ++i)
    label += (i ? ", " : "") + valueLabel(definition, i, p.values[i]);
  return label;
}

std::string markdownText(const nlohmann::json& definition,
                         const std::vector<SweepPointResult>& points) {
  std::ostringstream m;
  const bool track = definition.contains("inputs") && definition["inputs"].is_object() &&
                     definition["inputs"].contains("track");
  m << "# Sweep of `" << definition["scene"].get<std::string>() << "`\n\n"
    << definition["frames"].get<int>()
    << (track ? " frames per point, the first in order through the tracker (eval --track)."
              : " frames per point, evenly spread over the trajectory.")
    << " The renderer sees the swept mirror; the localizer a calibration fitted to the mirror "
       "it assumes. Success: a pose within the harness's thresholds; errors "
    << (track ? "of the pose itself (unfolded: a pose on the wrong half is metres off)"
              : "folded over the center symmetry")
    << ", over the frames with a pose.\n\n|";
  for (const std::string& n : paramNames(definition)) m << " " << n << " |";
  m << " success | with a pose | position median / p95 / worst (cm) | heading median / p95 (°) "
       "| calibration max error (cm) | xi | radial cm/px at 2 / 4 / 8 m |\n|";
  for (std::size_t i = 0; i < definition["params"].size() + 7; ++i) m << "---|";
  m << "\n";
  for (const SweepPointResult& p : points) {
    m << "|";
    for (std::size_t i = 0; i < p.values.size(); ++i)
      m << " " << valueLabel(definition, i, p.values[i]) << " |";
    m << " " << (std::isfinite(p.success_rate) ? orDash(100 * p.success_rate, 1) + " %" : "–")
      << " | " << (std::isfinite(p.with_pose_rate) ? orDash(100 * p.with_pose_rate, 1) + " %" : "–")
      << " | " << pair(p.position_median_m, p.position_p95_m, 100, 1) << " / "
      << orDash(100 * p.position_max_m, 1) << " | "
      << pair(p.heading_median_deg, p.heading_p95_deg, 1, 2) << " | "
      << orDash(100 * p.calibration_max_error_m, 2) << " | " << orDash(p.xi, 3) << " | "
      << orDash(p.radial_cm_per_px_at_2m, 1) << " / " << orDash(p.radial_cm_per_px_at_4m, 1)
      << " / " << orDash(p.radial_cm_per_px_at_8m, 1) << " |\n";
  }
  m << "\n![sweep](sweep.png)\n";
  return m.str();
}

// The points' errors by the robot's distance from the center spot (EvalResult::by_distance).
bool hasDistanceBins(const std::vector<SweepPointResult>& points) {
  return !points.empty() &&
         std::all_of(points.begin(), points.end(), [](const SweepPointResult& p) {
           return p.summary.is_object() && p.summary.contains("by_distance");
         });
}

double binFigure(const nlohmann::json& bin, const char* stat) {
  const nlohmann::json& e = bin["position_error_m"];
  return e.is_object() ? e[stat].get<double>() : SweepPointResult::kNone;
}

std::string distanceText(const nlohmann::json& definition,
                         const std::vector<SweepPointResult>& points) {
  if (!hasDistanceBins(points)) return "";
  std::ostringstream m;
  m << "\n## By the robot's distance from the center spot\n\n"
       "Position error median / p95 (cm) and success, over the frames in each band.\n\n| point |";
  const nlohmann::json& bins = points.front().summary["by_distance"];
  for (const auto& b : bins)
    m << " " << number(b["min_m"].get<double>()) << " – " << number(b["max_m"].get<double>())
      << " m |";
  m << "\n|---|";
  for (std::size_t i = 0; i < bins.size(); ++i) m << "---|";
  m << "\n";
  for (const SweepPointResult& p : points) {
    m << "| " << pointLabel(definition, p) << " |";
    for (const auto& b : p.summary["by_distance"]) {
      if (b["frames"].get<int>() == 0) {
        m << " – |";
        continue;
      }
      const nlohmann::json& rate = b["success_rate"];
      m << " " << pair(binFigure(b, "median"), binFigure(b, "p95"), 100, 1) << ", "
        << (rate.is_number() ? orDash(100 * rate.get<double>(), 0) + " %" : "–") << " |";
    }
    m << "\n";
  }
  m << "\n![by distance](by_distance.png)\n";
  return m.str();
}

void distancePlot(const nlohmann::json& definition, const std::vector<SweepPointResult>& points,
                  const std::string& path) {
  const std::vector<cv::Scalar> colors = {plot_colors::kBlue, plot_colors::kOrange,
                                          plot_colors::kGreen, plot_colors::kPurple,
                                          plot_colors::kGrey};
  Plot plot("median position error by the robot's distance from the center spot",
            "distance from the center spot (m, middle of each band)", "cm");
  for (std::size_t k = 0; k < points.size(); ++k) {
    PlotSeries s{pointLabel(definition, points[k]),
                 {},
                 colors[k % colors.size()],
                 k < colors.size() ? PlotSeries::Style::kLine : PlotSeries::Style::kDots,
                 2};
    for (const auto& b : points[k].summary["by_distance"]) {
      const double v = binFigure(b, "median");
      if (std::isfinite(v))
        s.points.emplace_back(0.5 * (b["min_m"].get<double>() + b["max_m"].get<double>()), 100 * v);
    }
    plot.add(s);
  }
  writeStackedPlots(path, {plot}, 960, 420);
}

// sweep.md's sections on the points that failed and on those the shard has not run yet.
std::string incompleteText(const nlohmann::json& definition,
                           const std::vector<SweepPointResult>& points) {
  std::ostringstream m;
  std::set<int> there;
  bool failed = false;
  for (const SweepPointResult& p : points) {
    there.insert(p.index);
    if (p.error.empty()) continue;
    if (!failed) m << "\n## Failed points\n\n";
    failed = true;
    m << "- point " << p.index << " (";
    for (std::size_t i = 0; i < p.values.size(); ++i) m << (i ? ", " : "") << number(p.values[i]);
    m << "): " << p.error << "\n";
  }
  std::vector<int> missing;
  for (const int i : shardIndices(definition)) {
    if (there.count(i) == 0) missing.push_back(i);
  }
  if (!missing.empty())
    m << "\n## Not run yet\n\n"
      << missing.size() << " point" << (missing.size() == 1 ? "" : "s") << ": "
      << indexList(missing) << "\n";
  return m.str();
}

// One parameter: errors and success against it.
void lineChart(const nlohmann::json& definition, const std::vector<SweepPointResult>& points,
               const std::string& path) {
  const std::string x = paramNames(definition).front();
  PlotSeries pm{"position median", {}, plot_colors::kBlue, PlotSeries::Style::kLine, 2};
  PlotSeries pp{"position p95", {}, plot_colors::kOrange, PlotSeries::Style::kLine, 2};
  PlotSeries hm{"heading median", {}, plot_colors::kBlue, PlotSeries::Style::kLine, 2};
  PlotSeries hp{"heading p95", {}, plot_colors::kOrange, PlotSeries::Style::kLine, 2};
  PlotSeries sr{"success, all frames", {}, plot_colors::kGreen, PlotSeries::Style::kLine, 2};
  PlotSeries sv{
      "success, circle >= 70 % visible", {}, plot_colors::kPurple, PlotSeries::Style::kLine, 2};
  for (const SweepPointResult& p : points) {
    const double v = p.values.at(0);
    pm.points.emplace_back(v, 100 * p.position_median_m);
    pp.points.emplace_back(v, 100 * p.position_p95_m);
    hm.points.emplace_back(v, p.heading_median_deg);
    hp.points.emplace_back(v, p.heading_p95_deg);
    sr.points.emplace_back(v, 100 * p.success_rate);
    sv.points.emplace_back(v, 100 * p.visible_success_rate);
  }
  std::vector<Plot> plots;
  plots.emplace_back("position error against " + x, x, "cm");
  plots.back().add(pm).add(pp);
  plots.emplace_back("heading error against " + x, x, "deg");
  plots.back().add(hm).add(hp);
  plots.emplace_back("success rate against " + x, x, "%");
  plots.back().add(sr).add(sv).yRange(0, 105).legendBottom();
  writeStackedPlots(path, plots, 960, 360);
}

// Two parameters: heat maps of success and median position error.
void heatMaps(const nlohmann::json& definition, const std::vector<SweepPointResult>& points,
              const std::string& path) {
  const std::vector<std::string> names = paramNames(definition);
  // Parameter k's values as sweep.json records its grid.
  const auto labels = [&](int k) {
    const nlohmann::json& p = definition["params"][k];
    std::vector<std::string> out;
    for (const double v : SweepParam{names[static_cast<std::size_t>(k)], p["from"].get<double>(),
                                     p["to"].get<double>(), p["steps"].get<int>()}
                              .values())
      out.push_back(number(v));
    return out;
  };
  const std::vector<std::string> rows = labels(0), columns = labels(1);
  // A point that failed is left blank; one without a figure is grey.
  const auto map = [&](const std::string& title,
                       const std::function<double(const SweepPointResult&)>& get, double dark,
                       double bright, const std::string& unit) {
    HeatMap m{title,
              names[1] + " (columns), " + names[0] + " (rows); " + unit,
              rows,
              columns,
              std::vector<std::optional<double>>(rows.size() * columns.size()),
              dark,
              bright,
              1};
    for (const SweepPointResult& p : points) m.cells.at(static_cast<std::size_t>(p.index)) = get(p);
    return m.render();
  };
  double worst = 0.0;
  for (const SweepPointResult& p : points) {
    if (std::isfinite(p.position_median_m)) worst = std::max(worst, 100 * p.position_median_m);
  }
  cv::Mat both;
  cv::vconcat(
      map(
          "success rate (%)", [](const SweepPointResult& p) { return 100 * p.success_rate; }, 100,
          0, "%"),
      map(
          "median position error (cm)",
          [](const SweepPointResult& p) { return 100 * p.position_median_m; }, 0, worst, "cm"),
      both);
  writePng(path, both);
}

}  // namespace

void writeSweep(const nlohmann::json& definition, std::vector<SweepPointResult> points,
                const std::string& dir_name) {
  const fs::path dir(dir_name);
  OutputFolder folder(dir_name);
  std::sort(points.begin(), points.end(),
            [](const SweepPointResult& a, const SweepPointResult& b) { return a.index < b.index; });
  nlohmann::json list = nlohmann::json::array();
  for (const SweepPointResult& p : points) list.push_back(toJson(p));
  writeFileAtomically((dir / "points.json").string(), list.dump(1) + "\n");
  std::vector<SweepPointResult> ran;
  for (const SweepPointResult& p : points) {
    if (p.error.empty()) ran.push_back(p);
  }
  writeFileAtomically((dir / "sweep.csv").string(), csvTable(definition).csv(ran));
  writeFileAtomically((dir / "sweep.md").string(), markdownText(definition, ran) +
                                                       distanceText(definition, ran) +
                                                       incompleteText(definition, points));
  if (hasDistanceBins(ran)) distancePlot(definition, ran, (dir / "by_distance.png").string());
  if (definition["params"].size() == 2) {
    heatMaps(definition, ran, (dir / "sweep.png").string());
  } else {
    lineChart(definition, ran, (dir / "sweep.png").string());
  }
  writeFileAtomically((dir / "sweep.json").string(), definition.dump(2) + "\n");
  folder.keep();
}

}  // namespace omnipitch

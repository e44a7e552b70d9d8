#include "omnipitch/harness/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <utility>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "sweep_detail.hpp"

// Running a shard's points in order, with --resume, progress and failed points.

namespace omnipitch {
namespace {

namespace fs = std::filesystem;
using sweep_detail::number;

std::string valuesText(const SweepDefinition& sweep, const SweepPoint& point) {
  std::string text;
  for (std::size_t i = 0; i < point.values.size(); ++i)
    text += fmt::format("{}{} = {}", i ? ", " : "", sweep.params[i].path, number(point.values[i]));
  return text;
}

// The points a folder already holds of this very sweep and shard (with --resume; failed
// ones run again), after saying what becomes of what it held.
std::map<int, SweepPointResult> pointsToKeep(const SweepRunOptions& o,
                                             const nlohmann::json& definition,
                                             std::size_t shard_points,
                                             const std::function<void(const std::string&)>& log) {
  std::map<int, SweepPointResult> done;
  const std::string def_path = (fs::path(o.out_dir) / "sweep.json").string();
  const bool earlier = fs::exists(def_path);
  if (o.resume && earlier) {
    const sweep_detail::ShardFolder before = sweep_detail::readShardFolder(o.out_dir);
    if (const auto d = sweep_detail::firstDifference(before.definition, definition))
      throw SpecError(
          fmt::format("--resume: {} is another sweep or shard: '{}' is {} there, {} in this run",
                      def_path, d->key, d->a, d->b));
    for (const SweepPointResult& p : before.points) {
      if (p.error.empty()) done.emplace(p.index, p);
    }
    log(fmt::format("sweep: resuming {}: {} of the shard's {} points done, {} to run", o.out_dir,
                    done.size(), shard_points, shard_points - done.size()));
  } else if (o.resume) {
    log(fmt::format("sweep: --resume: {} holds no sweep yet; starting it", o.out_dir));
  } else if (earlier) {
    log(fmt::format("sweep: {} held an earlier run; starting over (--resume keeps its points)",
                    o.out_dir));
  }
  return done;
}

}  // namespace

std::vector<SweepPointResult> runSweep(const SweepDefinition& sweep, int shard, int shards,
                                       const std::function<void(const std::string&)>& log) {
  SweepRunOptions options;
  options.shard = shard;
  options.shards = shards;
  options.log = log;
  return runSweep(sweep, options);
}

std::vector<SweepPointResult> runSweep(const SweepDefinition& sweep, const SweepRunOptions& o) {
  const auto log = [&o](const std::string& line) {
    if (o.log) o.log(line);
  };
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards)
    throw InputError(fmt::format("shard {} of {}: expected 0 <= I < N", o.shard, o.shards));
  const std::vector<SweepPoint> points = sweepPoints(sweep);
  std::vector<std::pair<SweepPoint, PointSetup>> mine;
  for (const SweepPoint& p : points) {
    PointSetup setup = setupPoint(sweep, p);  // every point: a bad value fails now
    if (p.index % o.shards == o.shard) mine.emplace_back(p, std::move(setup));
  }
  const nlohmann::json definition = sweepJson(sweep, o.shard, o.shards);

  std::map<int, SweepPointResult> done;  // by index: the points finished or failed
  const auto doneList = [&done] {
    std::vector<SweepPointResult> list;
    for (const auto& [index, p] : done) list.push_back(p);
    return list;
  };
  std::optional<OutputFolder> folder;
  if (!o.out_dir.empty()) {
    folder.emplace(o.out_dir, FolderClaim{"sweep", o.force});
    done = pointsToKeep(o, definition, mine.size(), log);
    writeSweep(definition, doneList(), o.out_dir);
    folder->keep();  // from now on the folder is a valid partial result
  }
  if (mine.empty())
    log(
        fmt::format("sweep: shard {}/{} holds none of the {} points (more shards than points); "
                    "it writes an empty shard folder",
                    o.shard, o.shards, points.size()));
  else if (static_cast<std::size_t>(o.shards) > points.size())
    log(fmt::format("sweep: warning: {} shards for {} points; shards {} .. {} will be empty",
                    o.shards, points.size(), points.size(), o.shards - 1));

  // The last point's frames, for the next point if its true scene is the same.
  RenderedFrames rendered;
  for (const auto& [point, setup] : mine) {
    if (done.count(point.index) > 0) continue;
    EvalOptions eval = setup.eval;
    eval.reuse = &rendered;
    eval.scene_key = setup.scene_key;
    // Progress within a point: a 2048 px point runs for a minute or more.
    double last_report = 0.0;
    if (o.log) {
      eval.progress = [&, index = point.index](int frames_done, int total, double seconds) {
        if (seconds - last_report < 10.0 || frames_done == total) return;
        last_report = seconds;
        log(fmt::format("sweep point {}/{}: {}/{} frames, {:.1f} frames/s", index + 1,
                        points.size(), frames_done, total, frames_done / std::max(seconds, 1e-9)));
      };
    }
    SweepPointResult result;
    try {
      const EvalResult r = evaluateScene(setup.scene, eval);
      result = sweep_detail::pointResult(point, setup, r);
      log(fmt::format(
          "sweep point {}/{} ({}): success {:.1f} %, position median {}, {:.1f} s{}",
          point.index + 1, points.size(), valuesText(sweep, point), 100 * r.summary.success_rate,
          std::isfinite(result.position_median_m)
              ? fmt::format("{:.1f} cm", 100 * result.position_median_m)
              : std::string("–"),
          r.wall_s, r.frames_rendered == 0 ? " (the last point's frames: the same scene)" : ""));
    } catch (const InputError& e) {  // bad data at this point; a bug stops the sweep
      result = SweepPointResult{};
      result.index = point.index;
      result.values = point.values;
      result.error = e.what();
      log(fmt::format("sweep point {}/{} ({}) failed: {}", point.index + 1, points.size(),
                      valuesText(sweep, point), result.error));
    }
    done[point.index] = std::move(result);
    if (!o.out_dir.empty()) writeSweep(definition, doneList(), o.out_dir);
  }
  return doneList();
}

}  // namespace omnipitch

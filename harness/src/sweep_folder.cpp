#include "omnipitch/harness/sweep.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <set>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/version.hpp"
#include "omnipitch/sim/gl_context.hpp"
#include "sweep_detail.hpp"

// A sweep's folders: sweep.json (what ran, on which inputs), reading a shard's folder back
// and checking it, and merging shards.

namespace omnipitch {
namespace {

namespace fs = std::filesystem;
using sweep_detail::indexList;
using sweep_detail::readShardFolder;
using sweep_detail::ShardFolder;

// A file as sweep.json records it: its canonical path and its content's digest.
void recordFile(nlohmann::json& files, const std::string& path) {
  if (path.empty()) return;
  files[fs::weakly_canonical(path).string()] = fileDigest(path);
}

// A shard's sweep.json as sweepJson() writes it, checked key by key before anything reads
// it: a damaged one is an error that names the file and the key, never a division by a
// zero step count or an index past the parameters.
void checkSweepDefinition(const nlohmann::json& def, const std::string& path) {
  JsonObjectReader r(def, path);
  r.string("scene");
  if (r.has("cameras")) {
    const nlohmann::json& cameras = r.raw("cameras");
    if (!cameras.is_array() || cameras.empty() ||
        !std::all_of(cameras.begin(), cameras.end(),
                     [](const nlohmann::json& c) { return c.is_string(); }))
      r.fail("cameras", "expected a list of camera file paths");
  }
  const nlohmann::json& params = r.raw("params");
  if (!params.is_array() || params.empty() || params.size() > 2)
    r.fail("params", "expected a list of one or two parameters");
  long long points = 1;
  for (std::size_t i = 0; i < params.size(); ++i) {
    JsonObjectReader p(params[i], path, "params." + std::to_string(i));
    p.string("path");
    p.number("from");
    p.number("to");
    const int steps = p.integer("steps");
    if (steps < 1 || steps > 1000)
      p.fail("steps", "expected 1 .. 1000, got " + std::to_string(steps));
    p.finish();
    points *= steps;
  }
  if (r.integer("points") != points)
    r.fail("points", "expected " + std::to_string(points) + ", the product of the steps");
  if (r.integer("frames") < 1) r.fail("frames", "expected >= 1");
  const nlohmann::json& seed = r.raw("seed");
  if (!seed.is_null() && !seed.is_number_unsigned())
    r.fail("seed", "expected null or an integer >= 0");
  JsonObjectReader shard = r.object("shard");
  const int count = shard.integer("count");
  if (count < 1) shard.fail("count", "expected >= 1");
  const int index = shard.integer("index");
  if (index < 0 || index >= count)
    shard.fail("index", fmt::format("expected 0 .. {}, got {}", count - 1, index));
  shard.finish();
  if (!r.raw("inputs").is_object()) r.fail("inputs", "expected an object");
  r.finish();
}

}  // namespace

namespace sweep_detail {

std::optional<JsonDifference> firstDifference(const nlohmann::json& a, const nlohmann::json& b,
                                              const std::string& key) {
  if (a == b) return std::nullopt;
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const std::string& k : keys) {
      const std::string sub = key.empty() ? k : key + "." + k;
      if (!a.contains(k) || !b.contains(k))
        return JsonDifference{sub, a.contains(k) ? a[k].dump() : "absent",
                              b.contains(k) ? b[k].dump() : "absent"};
      if (auto d = firstDifference(a[k], b[k], sub)) return d;
    }
  }
  const auto shortDump = [](const nlohmann::json& j) {
    std::string text = j.dump();
    return text.size() > 200 ? text.substr(0, 200) + "..." : text;
  };
  return JsonDifference{key.empty() ? "(the whole file)" : key, shortDump(a), shortDump(b)};
}

ShardFolder readShardFolder(const std::string& dir) {
  ShardFolder f{dir, {}, {}};
  const std::string def_path = (fs::path(dir) / "sweep.json").string();
  f.definition = readJsonFile(def_path);
  checkSweepDefinition(f.definition, def_path);
  const nlohmann::json& def = f.definition;
  std::vector<std::vector<double>> grid;  // the values of each point, by index
  {
    SweepDefinition s;
    for (const auto& p : def["params"])
      s.params.push_back({p["path"].get<std::string>(), p["from"].get<double>(),
                          p["to"].get<double>(), p["steps"].get<int>()});
    try {
      for (const SweepPoint& p : sweepPoints(s)) grid.push_back(p.values);
    } catch (const InputError& e) {  // SweepDefinition::check(): one path twice
      throw SpecError(def_path + ": field 'params': " + e.what());
    }
  }
  const int shard = def["shard"]["index"].get<int>(), shards = def["shard"]["count"].get<int>();
  const std::string points_path = (fs::path(dir) / "points.json").string();
  const nlohmann::json ps = readJsonFile(points_path);
  if (!ps.is_array()) throw SpecError(points_path + ": expected a list of points");
  std::set<int> seen;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const std::string where = points_path + ": point " + std::to_string(k) + " of the list";
    SweepPointResult p = sweepPointFromJson(ps[k], where);
    if (p.index < 0 || p.index >= static_cast<int>(grid.size()))
      throw SpecError(
          fmt::format("{}: 'index' {}: expected 0 .. {}", where, p.index, grid.size() - 1));
    if (p.index % shards != shard)
      throw SpecError(fmt::format("{}: 'index' {} is not a point of shard {}/{}", where, p.index,
                                  shard, shards));
    if (p.values != grid[static_cast<std::size_t>(p.index)])
      throw SpecError(fmt::format("{}: 'values' {} are not the grid's {} at point {}", where,
                                  nlohmann::json(p.values).dump(),
                                  nlohmann::json(grid[static_cast<std::size_t>(p.index)]).dump(),
                                  p.index));
    if (!seen.insert(p.index).second)
      throw SpecError(fmt::format("{}: point {} is there twice", points_path, p.index));
    f.points.push_back(std::move(p));
  }
  return f;
}

}  // namespace sweep_detail

using sweep_detail::firstDifference;

nlohmann::json sweepJson(const SweepDefinition& sweep, int shard, int shards) {
  nlohmann::json params = nlohmann::json::array();
  for (const SweepParam& p : sweep.params)
    params.push_back({{"path", p.path}, {"from", p.from}, {"to", p.to}, {"steps", p.steps}});
  int points = 1;
  for (const SweepParam& p : sweep.params) points *= p.steps;

  const Scene scene = loadScene(sweep.scene_path);
  nlohmann::json files = nlohmann::json::object();
  for (const std::string& path :
       {sweep.scene_path, scene.field_path, scene.mirror_path, scene.body_asset, scene.goal_asset,
        scene.camera && scene.camera->json.contains("calibration")
            ? scene.camera->json["calibration"].get<std::string>()
            : std::string(),
        sweep.eval.mask_path, sweep.eval.calib_path})
    recordFile(files, path);
  for (const PlacedAsset& robot : scene.robots) recordFile(files, robot.asset_path);
  for (const std::string& camera : sweep.cameras) recordFile(files, camera);
  if (scene.camera && fs::is_regular_file(scene.camera->source))
    recordFile(files, scene.camera->source);

  const LocalizerOptions& l = sweep.eval.localizer;
  nlohmann::json localizer = {
      {"canny.backend", cannyBackendName(l.canny.backend)},
      {"canny.thresholds_from_image", l.canny.thresholds_from_image},
      {"canny.high_factor", l.canny.high_factor},
      {"canny.low_factor", l.canny.low_factor},
  };
  for (const auto& [name, knob] : sweep_detail::localizerKnobs()) {
    const double v = knob.get(l);
    localizer[name] = knob.flag ? nlohmann::json(v != 0.0) : nlohmann::json(v);
  }
  // The OpenGL backend asked for (--gl, else OMNIPITCH_GL); none: GlContext's default.
  // llvmpipe gives the same bytes through either, a GPU need not.
  const std::optional<GlBackend> gl = sweep.eval.gl ? sweep.eval.gl : glBackendFromEnvironment();
  const auto pathOrNull = [](const std::string& path) {
    return path.empty() ? nlohmann::json(nullptr)
                        : nlohmann::json(fs::weakly_canonical(path).string());
  };
  nlohmann::json cameras = nlohmann::json::array();
  for (const std::string& c : sweep.cameras) cameras.push_back(fs::weakly_canonical(c).string());
  nlohmann::json out = {
      {"scene", fs::weakly_canonical(sweep.scene_path).string()},
      {"params", params},
      {"points", points},
      {"frames", sweep.frames},
      {"seed", sweep.eval.seed ? nlohmann::json(*sweep.eval.seed) : nlohmann::json(nullptr)},
      {"shard", {{"index", shard}, {"count", shards}}},
      {"inputs",
       {{"version", versionText()},
        {"files", files},
        {"mask", pathOrNull(sweep.eval.mask_path)},
        {"calibration",
         {{"file", pathOrNull(sweep.eval.calib_path)},
          {"degree", sweep.eval.calib_degree},
          {"max_distance_m", sweep.eval.calib_max_distance_m}}},
        {"localizer", localizer},
        {"gl", gl ? nlohmann::json(glBackendName(*gl)) : nlohmann::json(nullptr)}}}};
  if (!sweep.cameras.empty()) out["cameras"] = cameras;
  if (sweep.eval.track) {  // the tracker's options, at their base values
    nlohmann::json tracker;
    for (const TrackerOptionField& field : trackerOptionFields())
      tracker[field.name] = field.get(sweep.eval.tracker);
    out["inputs"]["track"] = {
        {"start_half", sweep.eval.start_half == StartHalf::kAny ? "any" : "own"},
        {"tracker", tracker}};
  }
  return out;
}

namespace {

// The shard folders read, checked to be of one sweep, their points by index.
struct Shards {
  std::vector<ShardFolder> folders;                               // points moved out
  nlohmann::json definition;                                      // the first's, less its shard
  std::map<int, std::pair<SweepPointResult, std::string>> found;  // index: the point, its folder
  std::set<int> counts;                                           // the shards' counts
};

Shards readShards(const std::vector<std::string>& dirs) {
  Shards s;
  for (const std::string& d : dirs) {
    ShardFolder f = readShardFolder(d);
    nlohmann::json def = f.definition;
    def.erase("shard");
    if (s.definition.is_null()) {
      s.definition = def;
    } else if (const auto diff = firstDifference(s.definition, def)) {
      throw SpecError(
          fmt::format("{}/sweep.json is not the sweep of {}/sweep.json: '{}' is {} "
                      "there, {} here",
                      d, dirs.front(), diff->key, diff->a, diff->b));
    }
    s.counts.insert(f.definition["shard"]["count"].get<int>());
    for (SweepPointResult& p : f.points) {
      if (s.found.count(p.index) > 0)
        throw SpecError(fmt::format("{}/points.json: point {} is also in {}", d, p.index,
                                    s.found[p.index].second));
      s.found.emplace(p.index, std::make_pair(std::move(p), d));
    }
    f.points.clear();
    s.folders.push_back(std::move(f));
  }
  return s;
}

// What keeps the shards from being the whole sweep: failed points (the first three), and
// the points no folder holds, by the shard that should have run them.
std::vector<std::string> mergeProblems(const Shards& s, SweepMergeSummary* summary) {
  std::vector<std::string> problems;
  for (const auto& [index, entry] : s.found) {
    if (entry.first.error.empty()) continue;
    ++summary->failed;
    if (summary->failed <= 3)
      problems.push_back(
          fmt::format("point {} failed in {} ({})", index, entry.second, entry.first.error));
  }
  if (summary->failed > 3) problems.push_back(fmt::format("{} more failed", summary->failed - 3));
  // The points no folder holds: not run yet by a shard given, or of a shard not given.
  std::map<std::string, std::vector<int>> not_run;  // folder: its shard's missing points
  std::vector<int> nowhere;
  for (int i = 0; i < summary->points; ++i) {
    if (s.found.count(i) > 0) continue;
    ++summary->missing;
    const ShardFolder* owner = nullptr;
    for (const ShardFolder& f : s.folders) {
      if (i % f.definition["shard"]["count"].get<int>() ==
          f.definition["shard"]["index"].get<int>())
        owner = &f;
    }
    if (owner) {
      not_run[owner->dir].push_back(i);
    } else {
      nowhere.push_back(i);
    }
  }
  for (const auto& [dir, indices] : not_run)
    problems.push_back(
        fmt::format("{} not run yet in {}",
                    (indices.size() == 1 ? "point " : "points ") + indexList(indices), dir));
  if (!nowhere.empty()) {
    std::string which = (nowhere.size() == 1 ? "point " : "points ") + indexList(nowhere) +
                        " in none of the folders";
    if (s.counts.size() == 1) {
      std::set<int> absent;
      for (const int i : nowhere) absent.insert(i % *s.counts.begin());
      std::vector<int> list(absent.begin(), absent.end());
      which += fmt::format(" (no folder of shard{} {} of {} given)", list.size() == 1 ? "" : "s",
                           indexList(list), *s.counts.begin());
    }
    problems.push_back(which);
  }
  return problems;
}

}  // namespace

SweepMergeSummary mergeSweeps(const std::vector<std::string>& dirs, const std::string& out_dir,
                              bool allow_partial) {
  if (dirs.empty()) throw InputError("sweep-merge: no shard folders given");
  Shards shards = readShards(dirs);
  SweepMergeSummary summary;
  summary.points = shards.definition["points"].get<int>();
  const std::vector<std::string> problems = mergeProblems(shards, &summary);
  if (!problems.empty() && !allow_partial) {
    std::string text;
    for (const std::string& p : problems) text += (text.empty() ? "" : "; ") + p;
    throw SpecError(
        fmt::format("sweep-merge: {} of {} points are missing or failed: {}; "
                    "--allow-partial merges the points there are",
                    summary.failed + summary.missing, summary.points, text));
  }
  std::vector<SweepPointResult> points;
  for (auto& [index, entry] : shards.found) points.push_back(std::move(entry.first));
  shards.definition["shard"] = {{"index", 0}, {"count", 1}};
  writeSweep(shards.definition, std::move(points), out_dir);
  return summary;
}

}  // namespace omnipitch

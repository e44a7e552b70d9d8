#pragma once
// Private to the sweep's files (sweep_grid, sweep_result, sweep_report, sweep_folder,
// sweep_run): what more than one of them needs.

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "omnipitch/harness/sweep.hpp"

namespace omnipitch::sweep_detail {

// A localizer option a sweep may set, and read back (the base value sweep.json records).
struct LocalizerKnob {
  std::function<double(const LocalizerOptions&)> get;
  std::function<void(LocalizerOptions&, double)> set;
  bool flag = false;  // an on/off option: recorded as true or false
};

// The localizer options a sweep's `localizer.` paths name, by the path's rest.
const std::map<std::string, LocalizerKnob>& localizerKnobs();

// A parameter's value as tables and messages print it (6 significant digits).
std::string number(double v);

// "3, 7, 11" (at most ten, then how many more).
std::string indexList(const std::vector<int>& indices);

// The indices of the sweep's points that belong to the folder's shard.
std::vector<int> shardIndices(const nlohmann::json& definition);

// A figure of a point, by its column.
double valueOf(const SweepPointResult& p, const SweepColumn& c);

// The figures of one point's evaluation and mirror.
SweepPointResult pointResult(const SweepPoint& point, const PointSetup& setup, const EvalResult& r);

// The first key at which `b` differs from `a` ("frames", "inputs.localizer.near_lines"),
// with both values; nullopt when they are equal.
struct JsonDifference {
  std::string key, a, b;
};
std::optional<JsonDifference> firstDifference(const nlohmann::json& a, const nlohmann::json& b,
                                              const std::string& key = "");

// A shard folder read back: its checked sweep.json and its points, each checked against it
// (index in the sweep and in the folder's shard, the grid's values, at most once).
struct ShardFolder {
  std::string dir;
  nlohmann::json definition;
  std::vector<SweepPointResult> points;
};
ShardFolder readShardFolder(const std::string& dir);

}  // namespace omnipitch::sweep_detail

// `omnipitch sweep` and `omnipitch sweep-merge`: mirror what-if studies.

#include <charconv>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <utility>

#include "commands.hpp"
#include "omnipitch/cli/cli.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/harness/sweep.hpp"

namespace omnipitch {
namespace {

struct SweepCliOptions {
  std::string scene, study, out, shard = "0/1";
  std::vector<std::string> params;
  int frames = 0;
  bool resume = false, force = false, track = false;
  EvalFlags flags;
};

// "I/N" with 0 <= I < N, nothing more; nullopt otherwise.
std::optional<std::pair<int, int>> parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const auto whole = [](const std::string& s, int* v) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
    return !s.empty() && ec == std::errc() && end == s.data() + s.size();
  };
  int shard = 0, shards = 0;
  if (!whole(text.substr(0, slash), &shard) || !whole(text.substr(slash + 1), &shards) ||
      shard < 0 || shards < 1 || shard >= shards)
    return std::nullopt;
  return std::make_pair(shard, shards);
}

int runSweepCommand(SweepCliOptions o, const CliIo& io) {
  SweepDefinition sweep;
  if (!o.study.empty()) {
    const SweepStudy study = readSweepStudy(o.study);
    sweep.scene_path = study.scene_path;
    sweep.params = study.params;
    sweep.frames = study.frames;
    sweep.cameras = study.cameras;
    sweep.eval.track = study.track;
  } else {
    sweep.scene_path = o.scene;
    for (const std::string& p : o.params) sweep.params.push_back(parseSweepParam(p));
  }
  if (o.frames > 0) sweep.frames = o.frames;
  if (o.track) sweep.eval.track = true;
  applyEvalFlags(o.flags, sweep.eval);
  const auto [shard, shards] = *parseShard(o.shard);  // checked while parsing
  SweepRunOptions run;
  run.shard = shard;
  run.shards = shards;
  run.out_dir = o.out;
  run.resume = o.resume;
  run.force = o.force;
  run.log = [&](const std::string& line) { io.err << line << "\n" << std::flush; };
  const std::vector<SweepPointResult> points = runSweep(sweep, run);
  std::vector<const SweepPointResult*> failed;
  for (const SweepPointResult& p : points) {
    if (!p.error.empty()) failed.push_back(&p);
  }
  io.out << "wrote " << points.size() - failed.size() << " point"
         << (points.size() - failed.size() == 1 ? "" : "s") << " to "
         << (std::filesystem::path(o.out) / "sweep.md").string() << "\n";
  if (!failed.empty()) {
    io.err << "omnipitch: sweep: " << failed.size() << " of " << points.size()
           << " points failed (points.json records each error; --resume runs them again); "
           << "point " << failed.front()->index << ": " << failed.front()->error << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void addSweepCommands(CLI::App& app, const CliIo& io, CliAction& action) {
  {
    auto o = std::make_shared<SweepCliOptions>();
    std::string paths;
    for (const std::string& p : sweepPaths()) paths += "\n  " + p;
    CLI::App* cmd = app.add_subcommand(
        "sweep", "Evaluate a scene over a grid of mirror, calibration, scene or localizer values");
    CLI::Option* scene = cmd->add_option("SCENE", o->scene, "scene file (JSON), with --param");
    CLI::Option* param =
        cmd->add_option("--param", o->params,
                        "PATH=FROM:TO:STEPS, once or twice (a grid); PATH is one of:" + paths)
            ->check(
                checkedBy([](const std::string& v) { parseSweepParam(v); }, "PATH=FROM:TO:STEPS"));
    cmd->add_option("--study", o->study,
                    "a study file (scenes/studies/*.json) in place of SCENE and --param")
        ->excludes(scene)
        ->excludes(param);
    scene->needs(param);
    cmd->add_option("--out", o->out, "output folder: sweep.csv, sweep.md, sweep.png")->required();
    addForceFlag(cmd, o->force);
    cmd->add_option("--frames", o->frames,
                    "frames per point, evenly spread (default 60); with --track the first this "
                    "many, in order")
        ->check(wholeNumberFrom(1));
    cmd->add_flag("--track", o->track,
                  "every point as `eval --track`: its frames in order through the tracker, "
                  "with the scene's odometry and heading sensor, scored unfolded (the "
                  "tracker.NAME paths need it)");
    cmd->add_option("--shard", o->shard,
                    "I/N: run every N-th point starting at I (0 <= I < N); merge with sweep-merge")
        ->check(CLI::Validator(
            [](std::string& value) {
              return parseShard(value) ? std::string()
                                       : "'" + value + "': expected I/N with 0 <= I < N, e.g. 0/4";
            },
            "I/N"));
    addEvalFlags(cmd, o->flags);
    cmd->add_flag("--resume", o->resume,
                  "keep the points --out already holds from the same sweep and shard (its "
                  "sweep.json must match) and run the rest, failed ones again");
    cmd->callback([&action, &io, o] {
      if (o->scene.empty() && o->study.empty())
        throw CLI::RequiredError("a SCENE with --param, or --study");
      action = [&io, o] { return runSweepCommand(*o, io); };
    });
  }
  {
    auto dirs = std::make_shared<std::vector<std::string>>();
    auto out = std::make_shared<std::string>();
    auto partial = std::make_shared<bool>(false), force = std::make_shared<bool>(false);
    CLI::App* cmd = app.add_subcommand(
        "sweep-merge", "Merge the folders of a sharded sweep into the outputs of a whole run");
    cmd->add_option("DIR", *dirs, "shard output folders")->required();
    cmd->add_option("--out", *out, "merged output folder")->required();
    addForceFlag(cmd, *force);
    cmd->add_flag("--allow-partial", *partial,
                  "merge even when points failed or are missing (sweep.md lists them)");
    cmd->callback([&action, &io, dirs, out, partial, force] {
      action = [&io, dirs, out, partial, force] {
        for (const std::string& dir : *dirs) {
          if (pathWithin(*out, dir))
            throw InputError("--out " + *out + ": is the shard folder " + dir +
                             " or lies inside it; the merged folder must be another");
        }
        OutputFolder folder(*out, FolderClaim{"sweep-merge", *force});
        const SweepMergeSummary s = mergeSweeps(*dirs, *out, *partial);
        folder.keep();
        io.out << "merged " << dirs->size() << (dirs->size() == 1 ? " folder" : " folders")
               << " into " << (std::filesystem::path(*out) / "sweep.md").string() << ": "
               << s.points - s.failed - s.missing << " of " << s.points << " points";
        if (s.failed + s.missing > 0)
          io.out << " (" << s.failed << " failed, " << s.missing << " missing)";
        io.out << "\n";
        return kExitOk;
      };
    });
  }
}

}  // namespace omnipitch

// `omnipitch eval`: scenes end to end, scored and reported; `omnipitch stress-scene`:
// writes an occlusion stress scene.

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "omnipitch/cli/cli.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/harness/eval_report.hpp"
#include "omnipitch/harness/score_estimates.hpp"
#include "omnipitch/sim/lab_scene.hpp"
#include "omnipitch/sim/scene.hpp"
#include "omnipitch/sim/stress_scene.hpp"

namespace omnipitch {
namespace {

struct EvalCliOptions {
  std::vector<std::string> scenes;
  std::string out_dir, calib, field, start_half = "own";
  int frames = 0, threads = 1;
  bool track = false, force = false;
  EvalFlags flags;
};

int runEval(const EvalCliOptions& o, const CliIo& io) {
  EvalOptions eo;
  eo.frames = o.frames;
  applyEvalFlags(o.flags, eo);
  eo.calib_path = o.calib;
  if (!o.field.empty()) eo.assumed_field = loadFieldSpec(o.field);
  eo.threads = o.threads;
  eo.track = o.track;
  eo.check_center = !o.track;  // the calibration against the frames' line edges
  eo.start_half = o.start_half == "any" ? StartHalf::kAny : StartHalf::kOwn;
  // Every scene is checked before the first is run: a typo in the last does not cost
  // the minutes of the others.
  std::vector<Scene> scenes;
  for (const std::string& path : o.scenes) scenes.push_back(loadScene(path));
  std::vector<std::string> stems;
  for (const std::string& path : o.scenes) {
    const std::string stem = std::filesystem::path(path).stem().string();
    for (const std::string& s : stems) {
      if (s == stem)
        throw InputError("two scenes named '" + stem + "': their reports would share a folder");
    }
    stems.push_back(stem);
  }

  OutputFolder folder(o.out_dir, FolderClaim{"eval", o.force});
  std::vector<EvalResult> results;
  for (std::size_t i = 0; i < o.scenes.size(); ++i) {
    double last_report = -10.0;
    eo.progress = [&](int done, int total, double seconds) {
      if (seconds - last_report < 2.0 && done != total) return;
      last_report = seconds;
      const double fps = done / std::max(seconds, 1e-9);
      io.err << fmt::format("eval {}: {}/{} frames, {:.1f} frames/s, {:.0f} s left\n", stems[i],
                            done, total, fps, (total - done) / std::max(fps, 1e-9))
             << std::flush;
    };
    results.push_back(evaluateScene(scenes[i], eo));
    if (const std::optional<CenterCheck>& check = results.back().center_check)
      io.err << centerCheckWarning(*check);
    const std::string dir =
        o.scenes.size() == 1 ? o.out_dir : (std::filesystem::path(o.out_dir) / stems[i]).string();
    writeEvalReport(results.back(), scenes[i].field, dir);
  }
  if (results.size() > 1) {
    nlohmann::json all = nlohmann::json::array();
    for (const EvalResult& r : results) all.push_back(summaryJson(r));
    writeFileAtomically((std::filesystem::path(o.out_dir) / "summary.json").string(),
                        nlohmann::json{{"scenes", all}}.dump(2) + "\n");
    writeFileAtomically((std::filesystem::path(o.out_dir) / "report.md").string(),
                        comparisonMarkdown(results));
  }
  folder.keep();
  io.out << summaryTable(results);
  io.out << "report: " << (std::filesystem::path(o.out_dir) / "report.md").string() << "\n";
  return kExitOk;
}

struct StressCliOptions {
  StressSceneOptions scene;
  std::string mode = "ring", out;
  std::int64_t seed = 1;
};

int runStressScene(StressCliOptions o, const CliIo& io) {
  checkOutputFile(o.out, FileKind::kJson, "--out");
  o.scene.mode = parseStressMode(o.mode);
  o.scene.seed = static_cast<std::uint64_t>(o.seed);
  const std::string dir = std::filesystem::absolute(o.out).parent_path().string();
  const nlohmann::json scene = makeStressScene(o.scene, dir);
  writeFileAtomically(o.out, sceneText(scene));
  loadScene(o.out);  // what was written loads
  io.out << "wrote " << o.out << ": " << o.scene.frames << " frames, " << o.scene.robots
         << " robots (" << o.mode << ")\n";
  return kExitOk;
}

struct LabCliOptions {
  LabSceneOptions scene;
  std::string out;
  std::int64_t seed = 1;
};

// The scene and, beside it, its field spec (OUT without .json, then .field.json).
int runLabScene(LabCliOptions o, const CliIo& io) {
  o.scene.seed = static_cast<std::uint64_t>(o.seed);
  const std::filesystem::path out = std::filesystem::absolute(o.out);
  const std::string field_name = out.stem().string() + ".field.json";
  const std::filesystem::path field_path = out.parent_path() / field_name;
  if (field_path == out) throw InputError(o.out + ": a scene may not be named *.field.json");
  checkOutputFile(o.out, FileKind::kJson, "--out");
  checkOutputFile(field_path.string(), FileKind::kJson, "--out's field spec");
  const LabScene lab = makeLabScene(o.scene, out.parent_path().string(), field_name);
  writeFileAtomically(field_path.string(), lab.field.dump(2) + "\n");
  writeFileAtomically(o.out, sceneText(lab.scene));
  const Scene scene = loadScene(o.out);  // what was written loads
  io.out << fmt::format(
      "wrote {} and {}: {} frames on a {:g} x {:g} m field, the carpet ending {:.2f} m beyond "
      "the lines, {} boxes of room, people and tape\n",
      o.out, field_path.string(), o.scene.frames, scene.field.length_m, scene.field.width_m,
      scene.field.run_off_edges_m.front(), scene.clutter.size());
  return kExitOk;
}

// eval
void addEvalCommand(CLI::App& app, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<EvalCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval", "Render scenes, localize every frame, score against ground truth and report");
  cmd->add_option("SCENE", o->scenes, "scene files (JSON, see scenes/README.md)")->required();
  cmd->add_option("--out", o->out_dir,
                  "report folder: summary.json, frames.csv, report.md and plots (one "
                  "subfolder per scene when there are several)")
      ->required();
  addForceFlag(cmd, o->force);
  cmd->add_option("--frames", o->frames,
                  "this many frames, evenly spread (default: all); with --track the first "
                  "this many, in order")
      ->check(wholeNumberFrom(1));
  CLI::Option* track =
      cmd->add_flag("--track", o->track,
                    "track mode: every frame in order at the scene's frame rate through the "
                    "tracker, with the scene's odometry and heading sensor, scored unfolded");
  cmd->add_option("--start-half", o->start_half,
                  "with --track: own (the robot starts on its own half, x < 0; default) or any")
      ->check(CLI::IsMember({"own", "any"}))
      ->needs(track);
  addEvalFlags(cmd, o->flags);
  cmd->add_option("--calib", o->calib,
                  "localize with this calibration (default: fitted to each scene's mirror)");
  cmd->add_option("--field", o->field,
                  "localize with this field spec (default: each scene's); another than the "
                  "scene's is a misfit study: which wrong poses get past the confidence bar");
  cmd->add_option("--threads", o->threads,
                  "localizer threads beside the renderer (0: one thread for everything)")
      ->check(CLI::Range(0, 64));
  cmd->callback([&action, &io, o] { action = [&io, o] { return runEval(*o, io); }; });
}

// score
void addScoreCommand(CLI::App& app, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<ScoreOptions>();
  auto field = std::make_shared<std::string>(), out = std::make_shared<std::string>();
  auto force = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "score",
      "Score poses another program produced from render's frames against render's truth: "
      "the same summary.json, report.md and plots as eval");
  cmd->add_option("--truth", o->truth_csv, "render's truth.csv")->required();
  cmd->add_option("--estimates", o->estimates_csv,
                  "CSV with x_m, y_m, theta_deg and frame (or image, e.g. localize's or "
                  "track's output); an empty x_m: no pose")
      ->required();
  cmd->add_option("--field", *field, "the field spec the frames were rendered on (the plots)")
      ->required();
  cmd->add_option("--out", *out, "report folder")->required();
  addForceFlag(cmd, *force);
  cmd->add_flag("--folded", o->folded,
                "fold the errors over the field's center symmetry, as eval does (default: "
                "the pose itself, a pose on the wrong half is metres off)");
  cmd->callback([&action, &io, o, field, out, force] {
    action = [&io, o, field, out, force] {
      OutputFolder folder(*out, FolderClaim{"score", *force});
      const FieldSpec spec = loadFieldSpec(*field);
      const EvalResult r = scoreEstimates(*o);
      writeEvalReport(r, spec, *out);
      folder.keep();
      const ScoreSummary& m = r.summary;
      io.out << fmt::format("scored {} frames ({}): {} with a pose, success {:.1f} %", m.frames,
                            r.unfolded ? "unfolded" : "folded", m.with_pose, 100 * m.success_rate);
      if (m.position_m.count)
        io.out << fmt::format(", position median {:.1f} / p95 {:.1f} cm, heading p95 {:.2f} deg",
                              100 * m.position_m.median, 100 * m.position_m.p95, m.heading_deg.p95);
      if (r.unfolded) {
        io.out << fmt::format(", right half {:.1f} %", 100 * r.right_half_share);
        if (r.half_unknown_share > 0)
          io.out << fmt::format(" (the half unknown in {:.1f} %)", 100 * r.half_unknown_share);
      }
      io.out << "\nreport: " << (std::filesystem::path(*out) / "report.md").string() << "\n";
      return kExitOk;
    };
  });
}

// stress-scene
void addStressSceneCommand(CLI::App& app, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<StressCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "stress-scene",
      "Write an occlusion stress scene: robots around or through the center circle");
  cmd->add_option("--base", o->scene.base_scene,
                  "scene whose field, mirror, assets and looks are kept")
      ->required();
  cmd->add_option("--out", o->out, "scene file to write")->required();
  cmd->add_option("--mode", o->mode,
                  "ring: random robots (0 .. N) 1.5 to 2.5 m from the center, every frame new; "
                  "drive: N robots driving through the circle while the camera robot circles it")
      ->check(CLI::IsMember({"ring", "drive"}));
  cmd->add_option("--robots", o->scene.robots, "robots, 1 .. 20")->check(CLI::Range(1, 20));
  cmd->add_option("--frames", o->scene.frames, "frames, 1 .. 100000")->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", o->seed, "random seed")->check(CLI::NonNegativeNumber);
  cmd->callback([&action, &io, o] { action = [&io, o] { return runStressScene(*o, io); }; });
}

// lab-scene
void addLabSceneCommand(CLI::App& app, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<LabCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "lab-scene",
      "Write a rendered lab drawn from a seed (sim/lab_scene.hpp): a 6 x 4 or 8 x 6 m field "
      "whose carpet ends near the lines, walls, furniture, tape, people on the field, a "
      "cross of struts, over-exposure and a colour cast; independent frames");
  cmd->add_option("--base", o->scene.base_scene, "scene whose mirror and assets are kept")
      ->required();
  cmd->add_option("--out", o->out,
                  "scene file to write; its field spec is written beside it as NAME.field.json")
      ->required();
  cmd->add_option("--frames", o->scene.frames, "frames, 1 .. 100000")->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", o->seed, "random seed")->check(CLI::NonNegativeNumber);
  cmd->callback([&action, &io, o] { action = [&io, o] { return runLabScene(*o, io); }; });
}

}  // namespace

void addEvalCommands(CLI::App& app, const CliIo& io, CliAction& action) {
  addEvalCommand(app, io, action);
  addScoreCommand(app, io, action);
  addStressSceneCommand(app, io, action);
  addLabSceneCommand(app, io, action);
}

}  // namespace omnipitch

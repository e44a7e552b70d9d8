// `omnipitch render`: a scene's frames with their ground truth.

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <ostream>
#include <sstream>

#include "commands.hpp"
#include "frame_source.hpp"
#include "omnipitch/cli/cli.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/units.hpp"
#include "omnipitch/harness/pose_csv.hpp"
#include "omnipitch/harness/track_csv.hpp"
#include "omnipitch/harness/twin.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"
#include "omnipitch/report/plot.hpp"
#include "omnipitch/sim/omni_renderer.hpp"

namespace omnipitch {
namespace {

struct RenderOptions {
  std::string scene_path, out_dir, poses_csv, gl, camera_path, calib_path, size;
  std::vector<std::string> poses;
  int frames = 0;
  double height_m = 0, rim_px = 0;
  bool force = false;
};

// --camera, or --calib with --height (and --size): the camera the scene is rendered through.
void replaceCamera(const RenderOptions& o, Scene* scene) {
  const std::string absolute = [](const std::string& p) {
    return std::filesystem::absolute(p).lexically_normal().string();
  }(o.camera_path.empty() ? o.calib_path : o.camera_path);
  if (!o.camera_path.empty()) {
    scene->camera = SceneCameraSpec{readJsonFile(absolute), absolute, nullptr};
    auto& json = scene->camera->json;
    if (json.is_object() && json.contains("calibration") && json["calibration"].is_string()) {
      json["calibration"] =
          (std::filesystem::path(absolute).parent_path() / json["calibration"].get<std::string>())
              .lexically_normal()
              .string();
    }
  } else {
    if (!(o.height_m > 0))
      throw InputError("--calib needs --height: the viewpoint's height above the floor, metres");
    const std::shared_ptr<const CameraModel> before = sceneCamera(*scene);
    int width = before->width(), rows = before->height();
    if (const std::optional<Eigen::Vector2i> made_for =
            RadialCalibration::load(absolute).imageSize()) {
      width = made_for->x();
      rows = made_for->y();
    }
    if (!o.size.empty()) {
      const Eigen::Vector2i size = parseImageSize("--size", o.size);
      width = size.x();
      rows = size.y();
    }
    scene->camera = SceneCameraSpec{{{"kind", "calibration"},
                                     {"calibration", absolute},
                                     {"viewpoint_height_m", o.height_m},
                                     {"width", width},
                                     {"height", rows},
                                     {"rim_radius_px", o.rim_px}},
                                    "--calib " + o.calib_path,
                                    nullptr};
  }
  scene->mirror_path.clear();
  sceneCamera(*scene);  // checked before anything is written
}

std::string numbered(const std::string& stem, int i) {
  return fmt::format("{}_{:06}.png", stem, i);
}

int runRender(const RenderOptions& o, const CliIo& io) {
  Scene scene = loadScene(o.scene_path);
  if (!o.camera_path.empty() || !o.calib_path.empty()) replaceCamera(o, &scene);
  std::vector<Pose2> poses = scene.trajectory;
  if (!o.poses.empty() || !o.poses_csv.empty()) {
    poses.clear();
    if (!o.poses_csv.empty()) poses = readPoseCsv(o.poses_csv);
    for (const std::string& p : o.poses) poses.push_back(parsePoseTriple(p, "--pose"));
  }
  if (o.frames > 0) {
    if (o.frames > static_cast<int>(poses.size())) {
      throw InputError("--frames " + std::to_string(o.frames) + ": only " +
                       std::to_string(poses.size()) + " poses to render");
    }
    poses.resize(static_cast<std::size_t>(o.frames));
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (!withinSurroundings(scene.field, poses[i].t))
      throw InputError(
          fmt::format("pose {} ({}, {}): outside the field's surroundings |x| <= {}, |y| <= {}", i,
                      poses[i].x(), poses[i].y(), scene.field.length_m / 2 + scene.field.border_m,
                      scene.field.width_m / 2 + scene.field.border_m));
  }
  OutputFolder folder(o.out_dir, FolderClaim{"render", o.force});
  OmniRenderer renderer(scene, glBackendOption(o.gl));
  std::ostringstream truth;
  truth << "frame,x_m,y_m,theta_deg,circle_visible\n";
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const int index = static_cast<int>(i);
    const RenderedFrame frame = renderer.render(poses[i], index);
    writePng((std::filesystem::path(o.out_dir) / numbered("frame", index)).string(), frame.image);
    writePng((std::filesystem::path(o.out_dir) / numbered("mask", index)).string(),
             frame.line_mask);
    truth << fmt::format("{},{:.6f},{:.6f},{:.6f},{:.4f}\n", index, poses[i].x(), poses[i].y(),
                         poses[i].theta * kDegPerRad, frame.circle_visible);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_report > std::chrono::seconds(2) || i + 1 == poses.size()) {
      last_report = now;
      const double seconds = std::chrono::duration<double>(now - start).count();
      const double fps = (i + 1) / seconds;
      io.err << "render: " << i + 1 << "/" << poses.size() << " frames, " << std::fixed;
      io.err.precision(1);
      io.err << fps << " fps, " << (poses.size() - i - 1) / fps << " s left\n";
      io.err.unsetf(std::ios::fixed);
    }
  }
  const std::filesystem::path dir(o.out_dir);
  std::string wrote = "truth.csv";
  // The robot's other sensors along the scene's own path (not along --pose or --poses).
  const bool own_path = o.poses.empty() && o.poses_csv.empty();
  if (own_path && scene.odometry) {
    std::vector<Pose2> motions =
        simulateOdometry(scene.trajectory, scene.kidnaps, *scene.odometry, scene.seed);
    motions.resize(poses.size());
    writeFileAtomically((dir / "odometry.csv").string(), odometryCsv(motions));
    wrote += ", odometry.csv";
  }
  if (own_path && scene.heading_sensor) {
    std::vector<double> headings =
        simulateHeading(scene.trajectory, *scene.heading_sensor, scene.seed);
    headings.resize(poses.size());
    writeFileAtomically((dir / "heading.csv").string(),
                        headingCsv(headings, scene.heading_sensor->sigma_deg * kRadPerDeg));
    wrote += ", heading.csv";
  }
  // Last: `score` and `eval` take a folder with its truth.csv for a finished render.
  writeFileAtomically((dir / "truth.csv").string(), truth.str());
  folder.keep();
  io.out << "wrote " << poses.size() << " frames, masks and " << wrote << " to " << o.out_dir
         << "\n";
  return kExitOk;
}

// `omnipitch twin`: each frame localized, its twin rendered through the frame's calibration
// at that pose, and the two compared by floor distance.
struct TwinCommandOptions {
  FrameSourceOptions source;
  std::vector<std::string> frames;
  std::string out_dir;
  TwinOptions twin;
  bool force = false;
};

std::string shareText(int part, int whole) {
  return whole > 0 ? fmt::format("{:5.1f} %", 100.0 * part / whole) : std::string("      -");
}

int runTwin(const TwinCommandOptions& o, const CliIo& io) {
  FrameSource source(o.source);
  TwinOptions options = o.twin;
  if (!(options.viewpoint_height_m > 0)) {
    // Checked before any frame is read: the calibration's own height, or --height.
    const auto& tilt = source.calibration().tilt();
    if (!tilt)
      throw InputError(
          "twin needs --height: the viewpoint's height above the floor, metres (the calibration "
          "has no tilt that says it)");
    options.viewpoint_height_m = tilt->viewpoint_height_m;
  }
  OutputFolder folder(o.out_dir, FolderClaim{"twin", o.force});
  nlohmann::json all = nlohmann::json::array();
  for (const std::string& path : o.frames) {
    const cv::Mat frame = source.read(path);
    const Localization l = source.localizer().localize(frame);
    const TwinResult t = makeTwin(frame, l, source.localizer().searchMask(), source.calibration(),
                                  source.field(), options);
    const std::string stem = std::filesystem::path(path).stem().string();
    writePng((std::filesystem::path(o.out_dir) / (stem + "_twin.png")).string(), t.side_by_side);
    nlohmann::json j = toJson(t);
    j["frame"] = path;
    all.push_back(j);
    io.out << fmt::format("{}: pose ({:.3f}, {:.3f}, {:.2f} deg)\n", path, t.pose.x(), t.pose.y(),
                          t.pose.theta * kDegPerRad)
           << "  floor band    twin's line edges matched    frame's line edges explained\n";
    std::vector<TwinBand> rows = t.bands;
    rows.push_back(t.all);
    for (const TwinBand& b : rows) {
      io.out << fmt::format("  {:>4.0f} - {:<4.0f} m  {} of {:>6}             {} of {:>6}\n",
                            b.from_m, b.to_m, shareText(b.twin_matched, b.twin_edges), b.twin_edges,
                            shareText(b.frame_explained, b.frame_edges), b.frame_edges);
    }
  }
  writeFileAtomically((std::filesystem::path(o.out_dir) / "twin.json").string(),
                      all.dump(2) + "\n");
  folder.keep();
  io.out << "wrote " << o.frames.size() << " twin(s) and twin.json to " << o.out_dir << "\n";
  return kExitOk;
}

}  // namespace

void addRenderCommand(CLI::App& app, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd =
      app.add_subcommand("render", "Render a scene's omni frames with line masks and ground truth");
  cmd->add_option("SCENE", o->scene_path, "scene file (JSON, see scenes/README.md)")->required();
  cmd->add_option("--out", o->out_dir, "output folder (created if missing)")->required();
  addForceFlag(cmd, o->force);
  addGlOption(cmd, o->gl);
  cmd->add_option("--frames", o->frames, "render only the first N poses")
      ->check(wholeNumberFrom(1));
  cmd->add_option("--pose", o->poses,
                  "render this pose instead of the trajectory: X,Y,THETA_DEG (repeatable)");
  cmd->add_option("--poses", o->poses_csv,
                  "render the poses of a CSV with header x_m,y_m,theta_deg");
  CLI::Option* camera = cmd->add_option(
      "--camera", o->camera_path,
      "render through this camera instead of the scene's (scenes/cameras/: a mirror profile, "
      "a calibration, a hyperbolic spec)");
  CLI::Option* calib = cmd->add_option(
      "--calib", o->calib_path,
      "render through this radial calibration (what localize --calib reads), seen from --height");
  cmd->add_option("--height", o->height_m,
                  "with --calib: the viewpoint's height above the floor, metres")
      ->check(finiteIn(0.01, 100));
  cmd->add_option("--size", o->size,
                  "with --calib: the image, WIDTHxHEIGHT (default: the calibration's frames', "
                  "else the scene's)");
  cmd->add_option("--rim", o->rim_px,
                  "with --calib: the mirror's image radius, pixels (what vignetting is relative "
                  "to; default: the calibration's reach)")
      ->check(finiteIn(0, 1e5));
  camera->excludes(calib);
  cmd->callback([&action, &io, o] { action = [&io, o] { return runRender(*o, io); }; });
}

void addTwinCommand(CLI::App& app, const CliIo& io, CliAction& action) {
  auto o = std::make_shared<TwinCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "twin",
      "Localize real frames, render each one's twin through its calibration at that pose, and "
      "compare their line edges by floor distance");
  cmd->add_option("FRAME", o->frames, "real omni frames (PNG, JPEG or BMP)")->required();
  addFrameSourceOptions(cmd, o->source);
  cmd->add_option("--height", o->twin.viewpoint_height_m,
                  "the viewpoint's height above the floor, metres (default: the calibration's "
                  "tilt height)")
      ->check(finiteIn(0.01, 100));
  cmd->add_option("--match-px", o->twin.match_px, "an edge this near is the same edge (default 2)")
      ->check(finiteIn(0.1, 50));
  cmd->add_option("--goal-asset", o->twin.goal_asset,
                  "glTF of a goal, drawn at both goal lines (default: none)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out_dir, "output folder: FRAME_twin.png per frame, twin.json")
      ->required();
  addForceFlag(cmd, o->force);
  cmd->callback([&action, &io, o] { action = [&io, o] { return runTwin(*o, io); }; });
}

}  // namespace omnipitch

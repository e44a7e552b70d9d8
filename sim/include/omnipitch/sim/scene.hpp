#pragma once
// A scene file (scenes/*.json, documented in scenes/README.md): which field and camera,
// where the camera robot goes, what else stands on and around the field, how it looks,
// and the sensor's imperfections. Paths inside are relative to the scene file.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/field/pose2.hpp"
#include "omnipitch/mirror/camera_model.hpp"
#include "omnipitch/mirror/mirror_spec.hpp"
#include "omnipitch/sim/mesh.hpp"
#include "omnipitch/sim/motion_sensors.hpp"

namespace omnipitch {

/// A glTF asset placed on the field (its frame's origin on the floor, z up).
struct PlacedAsset {
  std::string asset_path;  // resolved, absolute or relative to the working directory
  Pose2 field_from_asset;
  // A moving asset: one pose per frame of the trajectory (frame i stands at pose i);
  // empty for one standing still at field_from_asset.
  std::vector<Pose2> poses_per_frame;
};

/// A moving asset's pose `offset` frames (at most one either way) from frame `index` of
/// `per_frame`: between its poses of that frame and the next (offset > 0) or the one
/// before, the heading by the shorter way round; its poses repeat past either end.
/// `per_frame` must not be empty (an asset without poses stands at field_from_asset).
Pose2 poseAt(const std::vector<Pose2>& per_frame, int index, double offset);

/// A piece of clutter (field frame): a box (a wall, a table) or a person that fills the
/// box (appendPerson in omnipitch/sim/mesh.hpp).
struct ClutterBox {
  Eigen::Vector2d center_m;
  Eigen::Vector3d size_m;  // x, y before the yaw; z is the height above the floor
  double yaw_rad = 0.0;
  Eigen::Vector3d color;          // linear RGB in [0, 1]; a person's clothes
  std::optional<Posture> person;  // none: a box
};

struct SceneColors {
  Eigen::Vector3d carpet{0.10, 0.42, 0.12};
  double carpet_texture = 0.08;  // relative brightness variation of the carpet's texture
  Eigen::Vector3d lines{0.92, 0.92, 0.90};
  // Worn lines: the share of the paint lost where the lines are most worn, in patches a
  // few decimetres long (value noise from the seed); 0: new lines.
  double line_wear = 0.0;
  Eigen::Vector3d outside_mirror{0.03, 0.03, 0.03};  // pixels that do not see the mirror
  Eigen::Vector3d sky{0.55, 0.55, 0.58};             // rays that hit nothing (hall walls)
};

/// One distant light over the hall plus ambient light; shades the objects (the floor is
/// flat and evenly lit).
struct Lighting {
  double azimuth_rad = 0.59;    // direction towards the light, field frame
  double elevation_rad = 1.21;  // above the horizon
  double ambient = 0.55;        // share of the light that reaches every face
};

/// Uneven light on the floor, as under a hall's lamps: a smooth brightness factor
/// between `min` and 1 over the carpet and its lines (value noise on a `cell_m` lattice,
/// from the seed). `min` 1: even light.
struct FloorLight {
  double min = 1.0;
  double cell_m = 4.0;
};

/// The mirror holder's struts as the camera sees them: straight bars, fixed in the image,
/// from `from_px` off the image of the mirror axis out past the image's border, along
/// image azimuths (0: +u, the robot's +x; 90 deg: +v, the robot's +y).
struct MirrorStruts {
  std::vector<double> azimuths_rad;  // none: no struts
  double width_px = 10.0;
  double from_px = 0.0;
  Eigen::Vector3d color{0.02, 0.02, 0.02};
};

struct SensorEffects {
  double exposure = 1.0;       // gain on the linear image
  double vignetting = 0.2;     // brightness lost at the mirror rim (0: none)
  double blur_sigma_px = 0.5;  // Gaussian blur after the warp (0: none)
  double noise_sigma = 2.0;    // Gaussian noise, 8-bit levels (0: none)
  // Motion blur: the shutter open this long around each frame's instant, seconds (0: one
  // instant). The frame is the mean of `exposure_instants` renderings at instants spread
  // evenly over it (0: as many as keep the floor's image motion by the camera robot's own
  // between two of them within a pixel, at most kMaxExposureInstants), the camera robot at each
  // instant's pose along its trajectory and the moving robots between their poses of the frames
  // around it; the truth (pose, line mask, circle) is the middle instant's.
  double exposure_s = 0.0;
  int exposure_instants = 0;
  // White balance and colour cast: a gain per channel on the linear image (r, g, b).
  Eigen::Vector3d color_gain{1.0, 1.0, 1.0};
  // Over-exposure towards the rim (a mirror's edge reflecting lamps): the gain rises from
  // 1 at `over_exposure_from` times the rim's radius to `over_exposure_gain` at the rim,
  // and what it lifts past white saturates. Gain 1: none.
  double over_exposure_gain = 1.0;
  double over_exposure_from = 0.85;
  // Focus blur that grows towards the rim: a Gaussian of this sigma at the rim, growing
  // with the square of the radius from none at the image of the axis (0: none).
  double focus_blur_rim_px = 0.0;
};

/// A camera other than a hyperbolic mirror spec: the scene's `camera` key
/// (omnipitch/mirror/camera_spec.hpp, scenes/cameras/README.md).
struct SceneCameraSpec {
  nlohmann::json json;  // the camera object, its calibration path absolute
  std::string source;   // the file it came from, for messages
  // A camera built in code (omnipitch twin's calibration camera): used as it is, `json`
  // aside.
  std::shared_ptr<const CameraModel> model;
};

/// How the warp shades the floor's lines: the paint distance of each line element of the
/// sample's cell (the exact reference), or the nearest paint's distance baked once per scene
/// and read back (PaintDistanceTexture, the default: the same floor, its warp faster;
/// docs/renderer.md).
enum class FloorShading { kAnalytic, kBaked };

/// How large the cube's faces are: all square at cube_face_px, in the cube map's orientation
/// (the cube map's bytes), or each as many columns and rows as its own samples need, the side
/// faces with their rows in elevation (the default: 768 x 1792 at the sides for the default
/// mirror, the cube pass twice as fast; docs/renderer.md).
enum class CubeFaces { kSquare, kFitted };

struct Scene {
  std::string source;  // the scene file, for messages
  std::string field_path;
  std::string mirror_path;  // empty when `camera` is set
  FieldSpec field;
  // The camera: the hyperbolic mirror spec (the `mirror` key), or, when `camera` is set,
  // that camera (and `mirror` unused). sceneCamera() gives the model of either.
  MirrorSpec mirror;
  std::optional<SceneCameraSpec> camera;
  std::vector<Pose2> trajectory;  // field_from_robot of the camera robot, one per frame
                                  // (the kidnaps applied)
  double fps = 30.0;              // frames per second along it
  // The robot's other sensors (none when absent) and the events that carry it elsewhere.
  std::optional<OdometryModel> odometry;
  std::optional<HeadingSensorModel> heading_sensor;
  std::vector<KidnapEvent> kidnaps;
  std::string body_asset;  // the camera robot's own body (robot frame); empty: none (a scene
                           // built in code; scene files name one)
  std::vector<PlacedAsset> robots;
  std::string goal_asset;  // drawn behind both goal lines, empty for none
  std::optional<Eigen::Vector2d> ball_m;
  double ball_radius_m = 0.11;
  std::vector<ClutterBox> clutter;
  SceneColors colors;
  Lighting lighting;
  FloorLight floor_light;
  MirrorStruts struts;
  SensorEffects sensor;
  int supersample = 1;   // rays per pixel along each axis (lines are anti-aliased analytically)
  int cube_face_px = 0;  // 0: chosen from the mirror
  FloorShading floor_shading = FloorShading::kBaked;
  CubeFaces cube_faces = CubeFaces::kFitted;
  std::uint64_t seed = 1;
};

/// The scene's camera model (built anew: the spec may have been edited, as sweeps do).
std::shared_ptr<const CameraModel> sceneCamera(const Scene& scene);

/// Loads and checks a scene; throws SpecError naming the file and the field.
Scene loadScene(const std::string& path);
/// The same for a scene already read; `path` is where it would be (paths inside are
/// relative to its folder) and what messages name.
Scene sceneFromJson(const nlohmann::json& json, const std::string& path);

/// The most renderings a frame's exposure averages.
constexpr int kMaxExposureInstants = 15;

/// The most frames a scene's path may have: an hour at 100 frames/s (scenes/README.md).
constexpr int kMaxFrames = 360'000;

/// Poses at `fps` along straight legs between waypoints, each leg taking as long as the
/// slower of its translation (`speed_m_s`) and its rotation (`turn_rad_s`). Throws
/// InputError when that makes more than kMaxFrames poses.
std::vector<Pose2> trajectoryFromWaypoints(const std::vector<Pose2>& waypoints, double speed_m_s,
                                           double turn_rad_s, double fps);

}  // namespace omnipitch

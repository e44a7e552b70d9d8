#include "omnipitch/sim/scene.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <functional>

#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/sim/mesh.hpp"
#include "test_paths.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;

namespace {

// Writes a variant of scenes/standard.json (edited by `edit`) next to the original so that
// its relative paths still resolve, and returns its path.
std::string variant(const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = readJsonFile(test::sourcePath("scenes/standard.json"));
  edit(j);
  const auto dir = test::scratchDir("scene_" + name);
  // The variant lives outside scenes/: make its relative paths absolute.
  const auto absolute = [](nlohmann::json& value) {
    if (value.is_string() && !value.get<std::string>().empty() &&
        value.get<std::string>()[0] != '/') {
      value = test::sourcePath("scenes/" + value.get<std::string>());
    }
  };
  absolute(j["field"]);
  absolute(j["mirror"]);
  if (j.contains("goal_asset")) absolute(j["goal_asset"]);
  if (j["camera_robot"].contains("body_asset")) absolute(j["camera_robot"]["body_asset"]);
  if (j.contains("robots")) {
    for (auto& r : j["robots"]) {
      if (r.contains("asset")) absolute(r["asset"]);
    }
  }
  const std::string path = (dir / "scene.json").string();
  std::ofstream(path) << j.dump(2);
  return path;
}

}  // namespace

TEST_CASE("the standard scene loads with a trajectory that covers the field") {
  const Scene s = loadScene(test::sourcePath("scenes/standard.json"));
  CHECK(s.field.length_m == 22.0);
  CHECK(s.mirror.width == 1024);
  CHECK(s.robots.size() == 4);
  REQUIRE(s.trajectory.size() > 600);
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
  for (const Pose2& p : s.trajectory) {
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
  }
  CHECK(max_x - min_x >= 18.0);
  CHECK(max_y - min_y >= 10.0);
}

TEST_CASE("waypoints become 30 fps poses limited by speed and turn rate") {
  const std::vector<Pose2> way{Pose2(0, 0, 0), Pose2(3, 0, 0), Pose2(3, 0, M_PI / 2)};
  const std::vector<Pose2> poses = trajectoryFromWaypoints(way, 1.5, M_PI / 2, 30.0);
  // 3 m at 1.5 m/s = 2 s = 60 frames, then 90 degrees at 90 deg/s = 30 frames.
  REQUIRE(poses.size() == 1 + 60 + 30);
  CHECK(poses[30].x() == Approx(1.5));
  CHECK(poses[60].x() == Approx(3.0));
  CHECK(poses.back().theta == Approx(M_PI / 2));
  // Consecutive frames never move faster than the limits.
  for (std::size_t i = 1; i < poses.size(); ++i) {
    CHECK((poses[i].t - poses[i - 1].t).norm() <= 1.5 / 30 + 1e-12);
    CHECK(std::abs(wrapAngle(poses[i].theta - poses[i - 1].theta)) <= M_PI / 2 / 30 + 1e-12);
  }
}

TEST_CASE("the lab-like scene carries struts, uneven light and worn lines") {
  const Scene s = loadScene(test::sourcePath("scenes/robustness/lab_like.json"));
  REQUIRE(s.struts.azimuths_rad.size() == 3);
  CHECK(s.struts.azimuths_rad[1] == Approx(210.0 * M_PI / 180));
  CHECK(s.struts.width_px == 14.0);
  CHECK(s.floor_light.min == 0.35);
  CHECK(s.floor_light.cell_m == 5.0);
  CHECK(s.colors.line_wear == 0.6);
  // The rest is the standard scene's.
  CHECK(s.trajectory.size() ==
        loadScene(test::sourcePath("scenes/standard.json")).trajectory.size());
}

TEST_CASE("clutter is a box or a person of the posture its shape names") {
  const Scene scene = loadScene(variant("people", [](nlohmann::json& j) {
    j["clutter"] = {{{"center_m", {1.0, 2.0}}, {"size_m", {0.6, 0.5, 1.3}}, {"shape", "sitting"}},
                    {{"center_m", {3.0, 2.0}}, {"size_m", {1.0, 1.0, 1.0}}}};
  }));
  REQUIRE(scene.clutter.size() == 2);
  REQUIRE(scene.clutter[0].person);
  CHECK(*scene.clutter[0].person == Posture::kSitting);
  CHECK_FALSE(scene.clutter[1].person);
}

TEST_CASE("a person's parts fill its box, stand on the floor, and leave floor between the legs") {
  for (const auto& [posture, size] :
       {std::pair{Posture::kStanding, Eigen::Vector3d(0.3, 0.5, 1.75)},
        std::pair{Posture::kSitting, Eigen::Vector3d(0.6, 0.5, 1.3)},
        std::pair{Posture::kKneeling, Eigen::Vector3d(0.7, 0.5, 1.2)},
        std::pair{Posture::kStanding, Eigen::Vector3d(0.1, 0.8, 2.0)}}) {
    Mesh mesh;
    appendPerson(mesh, posture, size, {0.2, 0.3, 0.4});
    REQUIRE(mesh.vertices.size() % 3 == 0);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (const Vertex& v : mesh.vertices) {
      const Eigen::Vector3d p(v.position[0], v.position[1], v.position[2]);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    INFO("posture " << static_cast<int>(posture) << ", box " << size.transpose());
    CHECK(lo.x() >= -size.x() / 2 - 1e-6);
    CHECK(hi.x() <= size.x() / 2 + 1e-6);
    CHECK(lo.y() >= -size.y() / 2 - 1e-6);
    CHECK(hi.y() <= size.y() / 2 + 1e-6);
    CHECK(lo.z() == Approx(0.0).margin(1e-6));
    CHECK(hi.z() == Approx(size.z()));
  }
  // Standing: below the waist only the two legs, apart.
  Mesh standing;
  appendPerson(standing, Posture::kStanding, {0.3, 0.5, 1.75}, {0.2, 0.3, 0.4});
  int below_waist = 0;
  for (const Vertex& v : standing.vertices) {
    if (v.position[2] >= 0.8) continue;
    ++below_waist;
    CHECK(std::abs(v.position[1]) >= 0.03);
  }
  CHECK(below_waist > 0);
}

TEST_CASE("bad scene files get one error naming the file and the field") {
  SECTION("malformed JSON") {
    const auto dir = test::scratchDir("scene_malformed");
    const std::string path = (dir / "bad.json").string();
    std::ofstream(path) << "{\"field\": ";
    REQUIRE_THROWS_WITH(loadScene(path), Contains("bad.json") && Contains("malformed JSON"));
  }
  SECTION("unknown key") {
    const std::string path =
        variant("unknown", [](nlohmann::json& j) { j["robot"] = nlohmann::json::array(); });
    REQUIRE_THROWS_WITH(loadScene(path),
                        Contains(path) && Contains("'robot'") && Contains("unknown key"));
  }
  SECTION("missing asset") {
    const std::string path =
        variant("asset", [](nlohmann::json& j) { j["robots"][1]["asset"] = "assets/nope.gltf"; });
    REQUIRE_THROWS_WITH(loadScene(path), Contains("robots[1].asset") && Contains("not found"));
  }
  SECTION("broken asset") {
    const auto dir = test::scratchDir("scene_broken_asset");
    const std::string asset = (dir / "broken.gltf").string();
    std::ofstream(asset) << "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [";
    const std::string path = variant("broken", [&](nlohmann::json& j) { j["goal_asset"] = asset; });
    REQUIRE_THROWS_WITH(loadScene(path), Contains(path) && Contains("'goal_asset'") &&
                                             Contains(asset) && Contains("cannot load glTF"));
  }
  SECTION("negative size") {
    const std::string path =
        variant("negative", [](nlohmann::json& j) { j["clutter"][0]["size_m"][2] = -1.0; });
    REQUIRE_THROWS_WITH(loadScene(path), Contains("clutter[0].size_m") && Contains("> 0"));
  }
  SECTION("a floor shading that is not one") {
    const std::string path =
        variant("shading", [](nlohmann::json& j) { j["floor_shading"] = "fast"; });
    REQUIRE_THROWS_WITH(loadScene(path),
                        Contains("floor_shading") && Contains("\"analytic\" or \"baked\""));
  }
  SECTION("cube faces that are not a kind") {
    const std::string path =
        variant("faces", [](nlohmann::json& j) { j["cube_faces"] = "narrow"; });
    REQUIRE_THROWS_WITH(loadScene(path),
                        Contains("cube_faces") && Contains("\"square\" or \"fitted\""));
  }
  SECTION("a clutter shape that is not one") {
    const std::string path =
        variant("shape", [](nlohmann::json& j) { j["clutter"][0]["shape"] = "dancing"; });
    REQUIRE_THROWS_WITH(loadScene(path), Contains("clutter[0].shape") && Contains("'dancing'") &&
                                             Contains("box, standing, sitting or kneeling"));
  }
  SECTION("an event off the path, a kidnap that is no pose, odometry that is no model") {
    const std::string off = variant("event_frame", [](nlohmann::json& j) {
      j["events"] = {{{"frame", 5000}, {"kidnap", {0.0, 0.0, 0.0}}}};
    });
    REQUIRE_THROWS_WITH(loadScene(off), Contains("events[0].frame") && Contains("1 .. 1216"));
    const std::string bad = variant("event_kidnap", [](nlohmann::json& j) {
      j["events"] = {{{"frame", 10}, {"kidnap", "elsewhere"}}};
    });
    REQUIRE_THROWS_WITH(loadScene(bad), Contains("events[0].kidnap") && Contains("mirrored"));
    const std::string slip = variant("slip", [](nlohmann::json& j) {
      j["odometry"] = {{"slips", {{{"frame", 10}, {"frames", 0}}}}};
    });
    REQUIRE_THROWS_WITH(loadScene(slip), Contains("odometry.slips[0]"));
    const std::string far = variant("kidnap_outside", [](nlohmann::json& j) {
      j["events"] = {{{"frame", 10}, {"kidnap", {12.0, 7.0, 0.0}}}};
    });
    REQUIRE_THROWS_WITH(loadScene(far), Contains("outside"));
  }
  SECTION("a pose outside the field's surroundings") {
    const std::string path = variant("outside", [](nlohmann::json& j) {
      j["robots"][0]["pose"] = {40.0, 0.0, 0.0};
    });
    REQUIRE_THROWS_WITH(loadScene(path), Contains("robots[0].pose") && Contains("outside"));
  }
  SECTION("a moving robot with too few poses") {
    const std::string path = variant("moving", [](nlohmann::json& j) {
      j["robots"][0].erase("pose");
      j["robots"][0]["poses"] = {{0.0, 3.0, 0.0}, {0.0, 3.1, 0.0}};
    });
    REQUIRE_THROWS_WITH(loadScene(path), Contains("robots[0].poses") &&
                                             Contains("one pose per frame") && Contains("got 2"));
  }
  SECTION("a robot with both a pose and poses") {
    const std::string path = variant("pose_and_poses", [](nlohmann::json& j) {
      j["robots"][0]["poses"] = {{0.0, 3.0, 0.0}};
    });
    REQUIRE_THROWS_WITH(loadScene(path), Contains("robots[0].pose") && Contains("exactly one"));
  }
  SECTION("floor light brighter than full") {
    const std::string path = variant("floor_light", [](nlohmann::json& j) {
      j["floor_light"] = {{"min", 1.5}};
    });
    REQUIRE_THROWS_WITH(loadScene(path), Contains("floor_light.min") && Contains("[0, 1]"));
  }
  SECTION("struts without azimuths") {
    const std::string path = variant("struts", [](nlohmann::json& j) {
      j["mirror_struts"] = {{"azimuths_deg", nlohmann::json::array()}};
    });
    REQUIRE_THROWS_WITH(loadScene(path), Contains("mirror_struts.azimuths_deg"));
  }
  SECTION("more wear than paint") {
    const std::string path = variant("wear", [](nlohmann::json& j) {
      j["colors"] = {{"line_wear", 1.2}};
    });
    REQUIRE_THROWS_WITH(loadScene(path), Contains("colors.line_wear"));
  }
  SECTION("a light below the horizon") {
    const std::string path = variant("light", [](nlohmann::json& j) {
      j["lighting"] = {{"elevation_deg", -10.0}};
    });
    REQUIRE_THROWS_WITH(loadScene(path), Contains("lighting.elevation_deg"));
  }
  SECTION("both poses and waypoints") {
    const std::string path = variant("both", [](nlohmann::json& j) {
      j["camera_robot"]["poses"] = {{0, 0, 0}};
    });
    REQUIRE_THROWS_WITH(loadScene(path), Contains("exactly one of"));
  }
  SECTION("a broken field spec it refers to") {
    const std::string path =
        variant("field", [](nlohmann::json& j) { j["field"] = "fields/none.json"; });
    REQUIRE_THROWS_WITH(loadScene(path), Contains("none.json") && Contains("cannot open"));
  }
  SECTION("errors are SpecErrors") {
    const std::string path = variant("type", [](nlohmann::json& j) { j["seed"] = "one"; });
    REQUIRE_THROWS_AS(loadScene(path), SpecError);
  }
}

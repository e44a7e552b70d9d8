#include "scene_objects.hpp"

#include <array>
#include <cmath>

namespace omnipitch {

Eigen::Matrix4d liftPose(const Pose2& p) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<2, 2>() = p.rotation();
  m.block<2, 1>(0, 3) = p.t;
  return m;
}

void appendSphere(Mesh& mesh, double r, const Eigen::Vector3d& color) {
  constexpr int kRings = 12, kSegments = 24;
  const auto at = [&](int ring, int seg) {
    const double th = M_PI * ring / kRings, ph = 2 * M_PI * seg / kSegments;
    return Eigen::Vector3d(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph),
                           r * std::cos(th));
  };
  for (int i = 0; i < kRings; ++i) {
    for (int j = 0; j < kSegments; ++j) {
      const Eigen::Vector3d a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      for (const auto& tri :
           {std::array<Eigen::Vector3d, 3>{a, b, c}, std::array<Eigen::Vector3d, 3>{a, c, d}}) {
        for (const Eigen::Vector3d& p : tri) {
          const Eigen::Vector3f n = p.normalized().cast<float>();
          mesh.vertices.push_back({{float(p.x()), float(p.y()), float(p.z())},
                                   {n.x(), n.y(), n.z()},
                                   {float(color.x()), float(color.y()), float(color.z())}});
        }
      }
    }
  }
}

std::vector<SceneObject> sceneObjects(const Scene& scene) {
  std::vector<SceneObject> out;
  const auto add = [&](Mesh mesh, std::uint16_t id, const Eigen::Matrix4d& field_from_model) {
    out.push_back({std::move(mesh), id, field_from_model, false, {}});
    return &out.back();
  };
  if (!scene.body_asset.empty()) {
    add(loadGltfMesh(scene.body_asset), surface_id::kOwnBody, Eigen::Matrix4d::Identity())
        ->moves_with_camera = true;
  }
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    SceneObject* robot = add(loadGltfMesh(scene.robots[i].asset_path),
                             static_cast<std::uint16_t>(surface_id::kFirstRobot + i),
                             liftPose(scene.robots[i].field_from_asset));
    robot->per_frame = scene.robots[i].poses_per_frame;
  }
  if (!scene.goal_asset.empty()) {
    const Mesh goal = loadGltfMesh(scene.goal_asset);
    for (const double side : {1.0, -1.0}) {
      add(goal, surface_id::kGoal,
          liftPose(Pose2(side * scene.field.length_m / 2, 0.0, side > 0 ? M_PI : 0.0)));
    }
  }
  if (scene.ball_m) {
    Mesh ball;
    const double r = scene.ball_radius_m;
    appendSphere(ball, r, {0.95, 0.75, 0.10});
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<3, 1>(0, 3) = Eigen::Vector3d(scene.ball_m->x(), scene.ball_m->y(), r);
    add(std::move(ball), surface_id::kBall, m);
  }
  for (std::size_t i = 0; i < scene.clutter.size(); ++i) {
    const ClutterBox& c = scene.clutter[i];
    Mesh box;
    if (c.person) {
      appendPerson(box, *c.person, c.size_m, c.color);
    } else {
      appendBox(box, {-c.size_m.x() / 2, -c.size_m.y() / 2, 0},
                {c.size_m.x() / 2, c.size_m.y() / 2, c.size_m.z()}, c.color);
    }
    add(std::move(box), static_cast<std::uint16_t>(surface_id::kFirstClutter + i),
        liftPose(Pose2(c.center_m.x(), c.center_m.y(), c.yaw_rad)));
  }
  return out;
}

}  // namespace omnipitch

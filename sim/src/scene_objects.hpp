#pragma once
// Private to the renderer: what stands up in a scene (the camera robot's body, the other
// robots, the goals, the ball, clutter) as meshes placed in the field frame, worked out
// on the CPU before the cube pass uploads and draws them.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "omnipitch/field/pose2.hpp"
#include "omnipitch/sim/mesh.hpp"
#include "omnipitch/sim/scene.hpp"

namespace omnipitch {

/// A pose of the plane as a rigid motion of space: rotation about z, z = 0 kept.
Eigen::Matrix4d liftPose(const Pose2& p);

/// Appends a UV sphere of radius `r` about the origin (12 rings of 24 quads).
void appendSphere(Mesh& mesh, double r, const Eigen::Vector3d& color);

struct SceneObject {
  Mesh mesh;
  std::uint16_t id = surface_id::kNone;
  Eigen::Matrix4d field_from_model = Eigen::Matrix4d::Identity();
  bool moves_with_camera = false;  // the camera robot's body: model frame = robot frame
  std::vector<Pose2> per_frame;    // a moving object: where it stands in each frame (poseAt)
};

/// The scene's objects in drawing order: the camera robot's body first, then the robots,
/// the two goals (the asset's mouth faces +x from its origin on the goal line; the far
/// goal is turned), the ball, the clutter. Throws SpecError for an asset that cannot be
/// loaded.
std::vector<SceneObject> sceneObjects(const Scene& scene);

}  // namespace omnipitch

#pragma once
// Triangle meshes as the renderer draws them: interleaved position, normal and base
// color per vertex, in the mesh's own frame (metres, z up).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace omnipitch {

struct Vertex {
  std::array<float, 3> position;
  std::array<float, 3> normal;
  std::array<float, 3> color;  // linear RGB in [0, 1]
};

struct Mesh {
  std::vector<Vertex> vertices;  // three per triangle
};

/// Surface ids the renderer writes per sample (the line mask and the circle visibility
/// come from them). Field-line element i of FieldModel::elements() gets kFirstLine + i.
namespace surface_id {
constexpr std::uint16_t kNone = 0;  // off the mirror, sky
constexpr std::uint16_t kCarpet = 1;
constexpr std::uint16_t kFirstLine = 16;
constexpr std::uint16_t kOwnBody = 200;
constexpr std::uint16_t kGoal = 201;
constexpr std::uint16_t kBall = 202;
constexpr std::uint16_t kFirstRobot = 300;
constexpr std::uint16_t kFirstClutter = 1000;
}  // namespace surface_id

/// Adds an axis-aligned box (metres) with one color.
void appendBox(Mesh& mesh, const Eigen::Vector3d& min_corner, const Eigen::Vector3d& max_corner,
               const Eigen::Vector3d& color);

/// Adds a vertical prism with `sides` faces (3 or more) about the vertical through
/// `center`, its corners `radius` from it, from height z0 to z1, capped at both ends.
void appendPrism(Mesh& mesh, int sides, const Eigen::Vector2d& center, double radius, double z0,
                 double z1, const Eigen::Vector3d& color);

/// How a person is drawn: standing, sitting on a chair, or kneeling (facing +x).
enum class Posture { kStanding, kSitting, kKneeling };
/// "standing", "sitting", "kneeling" (a scene's clutter `shape`); parsePosture gives none
/// for any other name.
const char* postureName(Posture posture);
std::optional<Posture> parsePosture(const std::string& name);

/// Adds a person in `posture` that fills the box [-size.x/2, size.x/2] x [-size.y/2,
/// size.y/2] x [0, size.z] (depth along x, shoulders along y, height; metres): legs,
/// torso, arms and head of prisms and boxes (a chair under the sitting one), the clothes
/// `clothes` above the waist and a darker shade below, the head skin-coloured; the limbs'
/// and head's radii scale with min(size.y, 1.5 size.x), so the box holds every part. Its
/// shadow in an omni image is what a box's is not: two legs with floor between them.
void appendPerson(Mesh& mesh, Posture posture, const Eigen::Vector3d& size,
                  const Eigen::Vector3d& clothes);

/// The most triangles one glTF file may give (a robot model has thousands; a node used
/// many times over, or a huge count, would exhaust memory before the renderer ran).
constexpr std::size_t kMaxTriangles = 2'000'000;

/// Loads the triangles of a glTF 2.0 file (its default scene, node transforms applied,
/// base color factors as vertex colors). Throws SpecError naming the file and what is
/// wrong (missing file, no triangles, an accessor of an unsupported type, an index out of
/// range, a node that is its own ancestor, more than kMaxTriangles).
Mesh loadGltfMesh(const std::string& path);

}  // namespace omnipitch

#pragma once
// Triangle meshes as the renderer draws them: interleaved position, normal and base
// color per vertex, in the mesh's own frame (metres, z up).

#include <array>
#include <cstddef>
#include <cstdint>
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

/// The most triangles one glTF file may give (a robot model has thousands; a node used
/// many times over, or a huge count, would exhaust memory before the renderer ran).
constexpr std::size_t kMaxTriangles = 2'000'000;

/// Loads the triangles of a glTF 2.0 file (its default scene, node transforms applied,
/// base color factors as vertex colors). Throws SpecError naming the file and what is
/// wrong (missing file, no triangles, an accessor of an unsupported type, an index out of
/// range, a node that is its own ancestor, more than kMaxTriangles).
Mesh loadGltfMesh(const std::string& path);

}  // namespace omnipitch

#pragma once
// Triangle meshes as the renderer draws them: interleaved position, normal and base
// color per vertex, in the mesh's own frame (metres, z up).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omnipitch/field/field_model.hpp"

namespace omnipitch {

struct Vertex {
  std::array<float, 3> position;
  std::array<float, 3> normal;
  std::array<float, 3> color;  // linear RGB in [0, 1]
};

struct Mesh {
  std::vector<Vertex> vertices;  // three per triangle
};

/// Surface ids the renderer writes per pixel (the line mask and the circle visibility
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

/// The painted lines of a field as flat triangles on z = 0, one triangle list per
/// element (same order as FieldModel::elements()). Straight lines are extended by half a
/// line width at both ends so that corners close; arcs are cut into pieces of at most
/// `max_chord_m`.
std::vector<Mesh> fieldLineMeshes(const FieldModel& field, const Eigen::Vector3d& color,
                                  double max_chord_m = 0.02);

/// The centerlines of the same elements as line segments (vertex pairs, for GL_LINES),
/// arcs cut as above, disks as a cross through their center.
std::vector<Mesh> fieldCenterlineSegments(const FieldModel& field, double max_chord_m = 0.02);

/// Loads the triangles of a glTF 2.0 file (its default scene, node transforms applied,
/// base color factors as vertex colors). Throws SpecError naming the file and what is
/// wrong (missing file, no triangles, an accessor of an unsupported type).
Mesh loadGltfMesh(const std::string& path);

}  // namespace omnipitch

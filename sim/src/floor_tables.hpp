#pragma once
// Private to the renderer: what the warp shader knows of the floor, worked out once per
// scene on the CPU as plain data (the GL upload is the renderer's), so that the tests
// check it without a GL context.
//
//   FieldLineTable  the field's line elements in the shader's arrays (segments, arcs,
//                   disks; each with its surface id), within the shader's capacities
//   LineGrid        for each 25 cm cell of the floor, the elements whose paint comes
//                   within the margin of it: the candidates the shader tests a sample
//                   against, instead of every element
//   CarpetTexture   the floor's look: carpet brightness, floor light, line wear
//   PaintDistanceTexture  the paint's signed distance, half-width and id over the floor
//                   (floor_shading "baked"): one element to evaluate a sample, not a cell's

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "omnipitch/field/field_model.hpp"
#include "omnipitch/sim/scene.hpp"

namespace omnipitch {

/// The field's line elements as the warp shader's uniform arrays take them. Throws
/// InputError for a field with more elements of a kind than the shader holds
/// (shaders::kMaxSegments, kMaxArcs, kMaxDisks), or more than 64 in all (LineGrid's bits).
struct FieldLineTable {
  struct Segment {
    Eigen::Vector4f ends;  // a.x, a.y, b.x, b.y, metres, field frame
    std::uint32_t id;      // surface id: surface_id::kFirstLine + the element's index
  };
  struct Arc {
    Eigen::Vector4f circle;  // center x, y, radius, 0
    Eigen::Vector2f angles;  // start, sweep (radians)
    std::uint32_t id;
  };
  struct Disk {
    Eigen::Vector3f disk;  // center x, y, radius
    std::uint32_t id;
  };
  std::vector<Segment> segments;
  std::vector<Arc> arcs;
  std::vector<Disk> disks;

  explicit FieldLineTable(const FieldModel& field);
};

/// The candidate grid: cell (i, j) covers [origin + (i, j) cell, origin + (i + 1, j + 1)
/// cell); bit k of its two words is the k-th element in the shader's order (segments,
/// then arcs, then disks, each in the field model's order).
struct LineGrid {
  static constexpr double kCellM = 0.25;
  /// A sample's candidates are the elements whose paint is within this of it.
  static constexpr double kMarginM = 0.5;
  int nx = 0, ny = 0;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();
  std::vector<std::uint32_t> bits;  // two words a cell, row-major

  LineGrid(const FieldModel& field, const FieldSpec& spec);
  /// Whether element `k` (the shader's order) is a candidate in cell (i, j).
  bool has(int i, int j, int k) const {
    return (bits[(static_cast<std::size_t>(j) * nx + i) * 2 + k / 32] >> (k % 32)) & 1u;
  }
};

/// The floor's look over the whole carpet, at kTexelM a texel, mapped to 8 bits: r the
/// carpet's brightness noise, g the light on the floor, b the share of paint a line loses.
/// offset + scale x texel (in [0, 1]) gives the three factors the shader multiplies by.
struct CarpetTexture {
  static constexpr double kTexelM = 0.015;
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> texels;  // RGBA, row-major from the carpet's (-x, -y) corner
  Eigen::Vector3f offset = Eigen::Vector3f::Zero(), scale = Eigen::Vector3f::Zero();

  explicit CarpetTexture(const Scene& scene);
};

/// The paint's signed distance over the floor (floor_shading "baked"), sampled once per
/// scene at kTexelM a texel: per texel the distance from its center to the nearest paint
/// (negative on it), that element's half-width (half the line width; a mark's radius) and
/// its surface id. The warp then evaluates the coverage of one element, read from here,
/// instead of the candidates of LineGrid's cell. Coverage is monotone in the distance for
/// one half-width, so the nearest paint is the one that covers a sample most, as the
/// analytic warp's maximum over its candidates finds. The distance is piecewise linear
/// across a straight edge, so bilinear filtering reconstructs it exactly there (and within
/// kTexelM^2 / 8R near an arc of radius R). Centred on the field, reaching a texel beyond
/// its border; beyond that the shader adds the distance to the texture's edge.
struct PaintDistanceTexture {
  static constexpr double kTexelM = 0.01;
  int nx = 0, ny = 0;
  std::vector<float> distance_half;  // two floats a texel (RG), row-major from (-x, -y)
  std::vector<std::uint16_t> ids;    // the nearest element's surface id

  PaintDistanceTexture(const FieldModel& field, const FieldSpec& spec);
  double widthM() const { return nx * kTexelM; }
  double heightM() const { return ny * kTexelM; }
};

}  // namespace omnipitch

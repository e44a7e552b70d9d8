#include "floor_tables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <variant>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/random.hpp"
#include "omnipitch/sim/mesh.hpp"
#include "shaders.hpp"

namespace omnipitch {

namespace {

// Value noise over the carpet: per octave, lattice values in [-1, 1] every `cell` metres.
struct Octave {
  double cell, weight;
  int nx = 0, ny = 0;
  std::vector<double> values;
};

// The octaves' lattices over a carpet of half-sizes hx, hy, octave after octave, from
// `seed`.
std::vector<Octave> noiseOctaves(std::uint64_t seed, double hx, double hy,
                                 const std::vector<std::pair<double, double>>& cells_weights) {
  std::mt19937_64 rng(seed);
  std::vector<Octave> out;
  for (const auto& [cell, weight] : cells_weights) {
    out.push_back({cell, weight, 0, 0, {}});
    Octave& o = out.back();
    o.nx = static_cast<int>(std::ceil(2 * hx / o.cell)) + 2;
    o.ny = static_cast<int>(std::ceil(2 * hy / o.cell)) + 2;
    o.values.resize(static_cast<std::size_t>(o.nx) * o.ny);
    for (double& v : o.values) v = uniformIn(rng, -1.0, 1.0);
  }
  return out;
}

// The weighted sum of the octaves at texel (i, j) of `texel_m`, smoothly interpolated.
double noiseAt(const std::vector<Octave>& os, int i, int j, double texel_m) {
  const auto smooth = [](double f) { return f * f * (3 - 2 * f); };
  double n = 0.0;
  for (const Octave& o : os) {
    const double qx = (i + 0.5) * texel_m / o.cell, qy = (j + 0.5) * texel_m / o.cell;
    const int ix = static_cast<int>(qx), iy = static_cast<int>(qy);
    const double fx = smooth(qx - ix), fy = smooth(qy - iy);
    const auto at = [&](int x, int y) { return o.values[static_cast<std::size_t>(y) * o.nx + x]; };
    const double a = at(ix, iy) + fx * (at(ix + 1, iy) - at(ix, iy));
    const double b = at(ix, iy + 1) + fx * (at(ix + 1, iy + 1) - at(ix, iy + 1));
    n += o.weight * (a + fy * (b - a));
  }
  return n;
}

}  // namespace

FieldLineTable::FieldLineTable(const FieldModel& field) {
  for (std::size_t i = 0; i < field.elements().size(); ++i) {
    const LineElement& e = field.elements()[i];
    const auto id = static_cast<std::uint32_t>(surface_id::kFirstLine + i);
    if (const auto* s = std::get_if<omnipitch::Segment>(&e.shape)) {
      if (static_cast<int>(segments.size()) == shaders::kMaxSegments)
        throw InputError("field has more straight lines than the renderer draws");
      segments.push_back(
          {Eigen::Vector4f(float(s->a.x()), float(s->a.y()), float(s->b.x()), float(s->b.y())),
           id});
    } else if (const auto* a = std::get_if<omnipitch::Arc>(&e.shape)) {
      if (static_cast<int>(arcs.size()) == shaders::kMaxArcs)
        throw InputError("field has more arcs than the renderer draws");
      arcs.push_back(
          {Eigen::Vector4f(float(a->center.x()), float(a->center.y()), float(a->radius_m), 0.0f),
           Eigen::Vector2f(float(a->start_rad), float(a->sweep_rad)), id});
    } else {
      const omnipitch::Disk& d = std::get<omnipitch::Disk>(e.shape);
      if (static_cast<int>(disks.size()) == shaders::kMaxDisks)
        throw InputError("field has more marks than the renderer draws");
      disks.push_back(
          {Eigen::Vector3f(float(d.center.x()), float(d.center.y()), float(d.radius_m)), id});
    }
  }
  if (segments.size() + arcs.size() + disks.size() >
      static_cast<std::size_t>(shaders::kMaxElements))
    throw InputError("field has more than " + std::to_string(shaders::kMaxElements) +
                     " line elements");
}

// The candidate grid of the warp shader (see shaders.hpp): for every cell, the elements
// whose paint comes within the margin of it, in the shader's element order.
LineGrid::LineGrid(const FieldModel& field, const FieldSpec& spec) {
  constexpr double kCell = kCellM, kMargin = kMarginM;
  const double hx = spec.length_m / 2 + spec.border_m + 1.0;
  const double hy = spec.width_m / 2 + spec.border_m + 1.0;
  nx = static_cast<int>(std::ceil(2 * hx / kCell));
  ny = static_cast<int>(std::ceil(2 * hy / kCell));
  origin_m = Eigen::Vector2d(-hx, -hy);
  std::vector<const LineElement*> order;
  for (const auto kind : {0, 1, 2}) {
    for (const LineElement& e : field.elements()) {
      if (static_cast<int>(e.shape.index()) == kind) order.push_back(&e);
    }
  }
  const double reach = kMargin + std::sqrt(2.0) * kCell / 2;
  bits.assign(static_cast<std::size_t>(nx) * ny * 2, 0u);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d center(-hx + (i + 0.5) * kCell, -hy + (j + 0.5) * kCell);
      for (std::size_t k = 0; k < order.size(); ++k) {
        if (distanceToPaint(*order[k], center, spec.line_width_m) <= reach) {
          bits[(static_cast<std::size_t>(j) * nx + i) * 2 + k / 32] |= 1u << (k % 32);
        }
      }
    }
  }
}

// The floor's look over the whole carpet, at 1.5 cm per texel, sampled bilinearly (one
// texture fetch per sample instead of eight hashes, a fifth of the warp pass):
//  r: the carpet's brightness, value noise on a 3 cm lattice plus a 20 cm one around 1;
//  g: the light on the floor, between floor_light.min and 1 (value noise on its lattice);
//  b: the paint a line keeps, 1 - line_wear x (value noise in [0, 1] on 25 cm and 8 cm).
// Each from the scene's seed (the light and the wear from seeds of their own, so that
// the carpet stays the same when they change).
CarpetTexture::CarpetTexture(const Scene& scene) {
  constexpr double kTexel = kTexelM;
  const double hx = scene.field.length_m / 2 + scene.field.border_m;
  const double hy = scene.field.width_m / 2 + scene.field.border_m;
  nx = static_cast<int>(std::ceil(2 * hx / kTexel));
  ny = static_cast<int>(std::ceil(2 * hy / kTexel));
  const auto octaves = [&](std::uint64_t seed,
                           const std::vector<std::pair<double, double>>& cells_weights) {
    return noiseOctaves(seed, hx, hy, cells_weights);
  };
  const auto noise = [&](const std::vector<Octave>& os, int i, int j) {
    return noiseAt(os, i, j, kTexel);
  };
  const std::vector<Octave> carpet = octaves(scene.seed, {{0.03, 0.6}, {0.2, 0.4}});
  const FloorLight& light = scene.floor_light;
  const double wear = scene.colors.line_wear;
  const std::vector<Octave> lamps =
      light.min < 1.0 ? octaves(scene.seed ^ 0x6c69676874ull, {{light.cell_m, 1.0}})
                      : std::vector<Octave>{};
  const std::vector<Octave> worn =
      wear > 0.0 ? octaves(scene.seed ^ 0x77656172ull, {{0.25, 0.7}, {0.08, 0.3}})
                 : std::vector<Octave>{};
  // The texture holds each noise mapped to [0, 1] in 8 bits (llvmpipe filters RGBA8 on
  // its fast path: the warp pass 6 % faster than with RGB16F), and
  // u_carpet_offset + u_carpet_scale x texel gives the three factors: brightness
  // 1 + carpet_texture x (2 t - 1), light min + (1 - min) t, paint 1 - wear t (filtering
  // commutes with that map). The image moves by at most one grey level (0.35 % of the
  // values), the line mask not at all (20 frames of the standard scene).
  const auto unit = [](double noise_value) {
    return static_cast<std::uint8_t>(
        std::lround(255.0 * std::clamp(0.5 * (1.0 + noise_value), 0.0, 1.0)));
  };
  texels.assign(static_cast<std::size_t>(nx) * ny * 4, 255);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      std::uint8_t* t = &texels[(static_cast<std::size_t>(j) * nx + i) * 4];
      t[0] = unit(noise(carpet, i, j));
      t[1] = lamps.empty() ? 255 : unit(noise(lamps, i, j));
      t[2] = worn.empty() ? 0 : unit(noise(worn, i, j));
    }
  }
  const double texture = scene.colors.carpet_texture;
  const double light_min = lamps.empty() ? 1.0 : light.min;
  offset = Eigen::Vector3f(float(1.0 - texture), float(light_min), 1.0f);
  scale = Eigen::Vector3f(float(2.0 * texture), float(1.0 - light_min), float(-wear));
}

namespace {

// The warp shader's signed paint distances (negative on the paint), in float as there.
float segmentPaint(const Eigen::Vector2f& p, const Eigen::Vector4f& s, float half_width) {
  const Eigen::Vector2f a = s.head<2>(), b = s.tail<2>();
  const float len = (b - a).norm();
  const Eigen::Vector2f dir = (b - a) / len;
  const Eigen::Vector2f d = p - 0.5f * (a + b);
  const Eigen::Vector2f q(std::abs(d.dot(dir)) - 0.5f * len - half_width,
                          std::abs(d.x() * dir.y() - d.y() * dir.x()) - half_width);
  return q.cwiseMax(0.0f).norm() + std::min(std::max(q.x(), q.y()), 0.0f);
}

float arcPaint(const Eigen::Vector2f& p, const Eigen::Vector4f& arc, const Eigen::Vector2f& angles,
               float half_width) {
  const Eigen::Vector2f c = arc.head<2>();
  const Eigen::Vector2f d = p - c;
  float centerline = std::abs(d.norm() - arc.z());
  if (angles.y() < 6.2831853f) {
    constexpr float kTwoPi = 6.283185307179586f;
    float phi = std::atan2(d.y(), d.x()) - angles.x();
    phi -= kTwoPi * std::floor(phi / kTwoPi);
    if (phi > angles.y()) {
      const Eigen::Vector2f e0 =
          c + arc.z() * Eigen::Vector2f(std::cos(angles.x()), std::sin(angles.x()));
      const Eigen::Vector2f e1 = c + arc.z() * Eigen::Vector2f(std::cos(angles.x() + angles.y()),
                                                               std::sin(angles.x() + angles.y()));
      centerline = std::min((p - e0).norm(), (p - e1).norm());
    }
  }
  return centerline - half_width;
}

}  // namespace

PaintDistanceTexture::PaintDistanceTexture(const FieldModel& field, const FieldSpec& spec) {
  const FieldLineTable lines(field);
  const float t = float(kTexelM);
  nx = static_cast<int>(std::ceil((spec.length_m + 2 * spec.border_m) / kTexelM)) + 2;
  ny = static_cast<int>(std::ceil((spec.width_m + 2 * spec.border_m) / kTexelM)) + 2;
  const float half_width = float(spec.line_width_m / 2);
  const int num_segments = static_cast<int>(lines.segments.size());
  const int num_arc_end = num_segments + static_cast<int>(lines.arcs.size());
  const int num_end = num_arc_end + static_cast<int>(lines.disks.size());
  struct Paint {
    float distance, half;
    std::uint32_t id;
  };
  const auto paintOf = [&](int k, const Eigen::Vector2f& p) -> Paint {
    if (k < num_segments) {
      return {segmentPaint(p, lines.segments[k].ends, half_width), half_width,
              lines.segments[k].id};
    }
    if (k < num_arc_end) {
      const FieldLineTable::Arc& a = lines.arcs[k - num_segments];
      return {arcPaint(p, a.circle, a.angles, half_width), half_width, a.id};
    }
    const FieldLineTable::Disk& d = lines.disks[k - num_arc_end];
    return {(p - d.disk.head<2>()).norm() - d.disk.z(), d.disk.z(), d.id};
  };
  const auto texelAt = [&](int i, int j) {
    return Eigen::Vector2f((float(i) + 0.5f - 0.5f * float(nx)) * t,
                           (float(j) + 0.5f - 0.5f * float(ny)) * t);
  };
  distance_half.resize(static_cast<std::size_t>(nx) * ny * 2);
  ids.resize(static_cast<std::size_t>(nx) * ny);
  // Block by block of kBlock x kBlock texels: every distance is 1-Lipschitz, so an element
  // whose distance at the block's middle exceeds the least there by more than the block's
  // diagonal is nearest at none of its texels; the others are evaluated at each.
  constexpr int kBlock = 16;
  const float reach = std::sqrt(2.0f) * kBlock * t + 1e-4f;  // the diagonal, and rounding
  std::vector<int> candidates;
  for (int bj = 0; bj < ny; bj += kBlock) {
    for (int bi = 0; bi < nx; bi += kBlock) {
      const Eigen::Vector2f middle =
          0.5f * (texelAt(bi, bj) + texelAt(bi + kBlock - 1, bj + kBlock - 1));
      std::vector<float> at_middle(static_cast<std::size_t>(num_end));
      for (int k = 0; k < num_end; ++k) at_middle[k] = paintOf(k, middle).distance;
      const float least = *std::min_element(at_middle.begin(), at_middle.end());
      candidates.clear();
      for (int k = 0; k < num_end; ++k) {
        if (at_middle[k] - least <= reach) candidates.push_back(k);
      }
      for (int j = bj; j < std::min(bj + kBlock, ny); ++j) {
        for (int i = bi; i < std::min(bi + kBlock, nx); ++i) {
          const Eigen::Vector2f p = texelAt(i, j);
          Paint nearest{std::numeric_limits<float>::infinity(), half_width, 0};
          for (const int k : candidates) {
            const Paint paint = paintOf(k, p);
            if (paint.distance < nearest.distance) nearest = paint;
          }
          const std::size_t at = static_cast<std::size_t>(j) * nx + i;
          distance_half[2 * at] = nearest.distance;
          distance_half[2 * at + 1] = nearest.half;
          ids[at] = static_cast<std::uint16_t>(nearest.id);
        }
      }
    }
  }
}

}  // namespace omnipitch

// What the warp shader knows of the floor, checked without a GL context: the field's
// lines in its arrays, the candidate grid against the paint's distance to every sample
// point, and the carpet's texture against its seed and its options.

#include "floor_tables.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <variant>

#include "omnipitch/common/error.hpp"
#include "omnipitch/sim/mesh.hpp"
#include "shaders.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

const Scene& standardScene() {
  static const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  return scene;
}

}  // namespace

TEST_CASE("the field's lines fill the shader's arrays, each with its element's surface id") {
  const FieldModel field(standardScene().field);
  const FieldLineTable lines(field);
  std::size_t segments = 0, arcs = 0, disks = 0;
  for (std::size_t i = 0; i < field.elements().size(); ++i) {
    const auto& shape = field.elements()[i].shape;
    const std::uint32_t id = surface_id::kFirstLine + static_cast<std::uint32_t>(i);
    if (const auto* s = std::get_if<Segment>(&shape)) {
      REQUIRE(segments < lines.segments.size());
      CHECK(lines.segments[segments].id == id);
      CHECK(lines.segments[segments].ends[2] == float(s->b.x()));
      ++segments;
    } else if (const auto* a = std::get_if<Arc>(&shape)) {
      REQUIRE(arcs < lines.arcs.size());
      CHECK(lines.arcs[arcs].id == id);
      CHECK(lines.arcs[arcs].circle[2] == float(a->radius_m));
      ++arcs;
    } else {
      REQUIRE(disks < lines.disks.size());
      CHECK(lines.disks[disks++].id == id);
    }
  }
  CHECK(segments == lines.segments.size());
  CHECK(arcs == lines.arcs.size());
  CHECK(disks == lines.disks.size());
}

TEST_CASE("the largest field a spec may give fits the shader's arrays; a larger one is refused") {
  FieldSpec spec = standardScene().field;
  for (int i = 0; i < kMaxMarkings; ++i)
    spec.markings.push_back({-5.0, 0.1 * i + 0.05, 5.0, 0.1 * i + 0.05});
  const FieldLineTable lines{FieldModel(spec)};
  CHECK(static_cast<int>(lines.segments.size()) <= shaders::kMaxSegments);
  CHECK(lines.segments.size() + lines.arcs.size() + lines.disks.size() <= 64);
  // One marking more: the spec, not the renderer, says so (naming the renderer's bound).
  spec.markings.push_back({-5.0, -0.5, 5.0, -0.5});
  CHECK_THROWS_AS(FieldModel(spec), InputError);
  CHECK_THROWS_WITH(FieldModel(spec), Catch::Matchers::Contains("markings") &&
                                          Catch::Matchers::Contains("renderer draws"));
}

TEST_CASE("every point's cell names each element whose paint comes within the margin") {
  const Scene& scene = standardScene();
  const FieldModel field(scene.field);
  const LineGrid grid(field, scene.field);
  // The shader's order: segments, then arcs, then disks.
  std::vector<const LineElement*> order;
  for (const std::size_t kind : {0u, 1u, 2u}) {
    for (const LineElement& e : field.elements()) {
      if (e.shape.index() == kind) order.push_back(&e);
    }
  }
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<double> ux(grid.origin_m.x(), -grid.origin_m.x()),
      uy(grid.origin_m.y(), -grid.origin_m.y());
  int near = 0;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    const int i = static_cast<int>((p.x() - grid.origin_m.x()) / LineGrid::kCellM);
    const int j = static_cast<int>((p.y() - grid.origin_m.y()) / LineGrid::kCellM);
    if (i < 0 || j < 0 || i >= grid.nx || j >= grid.ny) continue;
    for (std::size_t k = 0; k < order.size(); ++k) {
      if (distanceToPaint(*order[k], p, scene.field.line_width_m) > LineGrid::kMarginM) continue;
      ++near;
      INFO("point " << p.transpose() << ", element " << k);
      CHECK(grid.has(i, j, static_cast<int>(k)));
    }
  }
  CHECK(near > 1000);
  // Far from every line (the carpet's corner beyond the border): no candidates.
  CHECK_FALSE(grid.has(0, 0, 0));
}

TEST_CASE("the carpet's texture is its seed's: the same bytes again, others for another seed") {
  Scene scene = standardScene();
  const CarpetTexture a(scene), again(scene);
  CHECK(a.texels == again.texels);
  CHECK(a.nx == static_cast<int>(std::ceil((scene.field.length_m + 2 * scene.field.border_m) /
                                           CarpetTexture::kTexelM)));
  // The factors: brightness 1 +- carpet_texture, full light where floor_light is off.
  CHECK(a.offset[0] == Approx(1 - scene.colors.carpet_texture));
  CHECK(a.offset[0] + a.scale[0] == Approx(1 + scene.colors.carpet_texture));
  scene.seed += 1;
  const CarpetTexture other(scene);
  CHECK(other.texels != a.texels);
  // No wear: the paint keeps everything; uneven light only where asked for.
  scene.colors.line_wear = 0.0;
  scene.floor_light.min = 1.0;
  const CarpetTexture plain(scene);
  bool no_wear = true, full_light = true;
  for (std::size_t t = 0; t < plain.texels.size(); t += 4) {
    full_light = full_light && plain.texels[t + 1] == 255;
    no_wear = no_wear && plain.texels[t + 2] == 0;
  }
  CHECK(full_light);
  CHECK(no_wear);
  CHECK(plain.offset[1] == 1.0f);
  scene.colors.line_wear = 0.5;
  scene.floor_light.min = 0.6;
  const CarpetTexture worn(scene);
  CHECK(worn.scale[2] == -0.5f);
  CHECK(worn.offset[1] == Approx(0.6));
  // The carpet's own noise does not change with the light and the wear (seeds of their own).
  for (std::size_t t = 0; t < worn.texels.size(); t += 4) {
    if (worn.texels[t] != plain.texels[t]) FAIL("texel " << t / 4 << ": carpet noise moved");
  }
}

// The paint distance of floor_shading "baked", read as the warp reads it (bilinearly, from
// the texel centers), against the field model's own distance to the paint at random points
// within 0.3 m of a line (where a sample's coverage depends on it): exact across straight
// edges, within a millimetre where the nearest paint changes (a corner, a crossing); and
// each texel's id is its nearest element's.
TEST_CASE("the baked paint distance is the field's, and its ids the nearest element's") {
  const Scene& scene = standardScene();
  const FieldModel field(scene.field);
  const PaintDistanceTexture paint(field, scene.field);
  const double t = PaintDistanceTexture::kTexelM;
  const auto texel = [&](int i, int j, int channel) {
    i = std::clamp(i, 0, paint.nx - 1);
    j = std::clamp(j, 0, paint.ny - 1);
    return double(paint.distance_half[(static_cast<std::size_t>(j) * paint.nx + i) * 2 + channel]);
  };
  const auto bilinear = [&](const Eigen::Vector2d& p) {
    const double x = (p.x() + paint.widthM() / 2) / t - 0.5,
                 y = (p.y() + paint.heightM() / 2) / t - 0.5;
    const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
    const double fx = x - i, fy = y - j;
    const double a = texel(i, j, 0) + fx * (texel(i + 1, j, 0) - texel(i, j, 0));
    const double b = texel(i, j + 1, 0) + fx * (texel(i + 1, j + 1, 0) - texel(i, j + 1, 0));
    return a + fy * (b - a);
  };
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> ux(-paint.widthM() / 2, paint.widthM() / 2),
      uy(-paint.heightM() / 2, paint.heightM() / 2);
  int near = 0, within_mm = 0;
  double worst = 0;
  while (near < 20000) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    const double exact = field.distanceToNearestPaint(p);
    if (exact <= 2 * t || exact > 0.3) continue;  // off the paint, a texel's reach beyond it
    ++near;
    const double e = std::abs(bilinear(p) - exact);
    worst = std::max(worst, e);
    within_mm += e <= 0.001;
  }
  INFO("worst " << worst << " m");
  CHECK(within_mm >= 0.99 * near);
  CHECK(worst <= t / 2);
  // Ids at texel centers clear of the paint and of a tie between two elements.
  int checked = 0;
  for (int j = 0; j < paint.ny; j += 7) {
    for (int i = 0; i < paint.nx; i += 7) {
      const Eigen::Vector2d c((i + 0.5) * t - paint.widthM() / 2,
                              (j + 0.5) * t - paint.heightM() / 2);
      std::vector<double> d;
      for (const LineElement& e : field.elements())
        d.push_back(distanceToPaint(e, c, scene.field.line_width_m));
      std::vector<double> sorted = d;
      std::sort(sorted.begin(), sorted.end());
      if (sorted[0] <= 0.0 || sorted[1] - sorted[0] < 0.001) continue;
      ++checked;
      const auto nearest =
          static_cast<std::size_t>(std::min_element(d.begin(), d.end()) - d.begin());
      INFO("texel " << i << ", " << j);
      CHECK(paint.ids[static_cast<std::size_t>(j) * paint.nx + i] ==
            surface_id::kFirstLine + nearest);
      CHECK(texel(i, j, 0) == Approx(sorted[0]).margin(1e-5));
    }
  }
  CHECK(checked > 50000);
}

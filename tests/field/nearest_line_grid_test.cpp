#include "omnipitch/field/nearest_line_grid.hpp"

#include <catch2/catch.hpp>

#include <optional>
#include <random>

#include "test_paths.hpp"

using namespace omnipitch;

TEST_CASE("the nearest line grid answers exactly what the field model answers") {
  const FieldModel model(loadFieldSpec(test::sourcePath("scenes/fields/msl2023.json")));
  // Coarse cells make wrong candidate lists likelier to show; 2 m cells hold more
  // candidates than a cell's word keeps itself.
  for (const double cell : {0.1, 0.5, 2.0}) {
    const NearestLineGrid grid(model, cell);
    std::mt19937 rng(7);
    // Over the field, its border, the grid's margin and beyond it.
    std::uniform_real_distribution<double> x(-17.0, 17.0), y(-12.0, 12.0);
    for (int i = 0; i < 20000; ++i) {
      const Eigen::Vector2d p(x(rng), y(rng));
      const Eigen::Vector2d expected = model.nearestCenterlinePoint(p);
      const Eigen::Vector2d got = grid.nearestCenterlinePoint(p);
      INFO("cell " << cell << " m, p = (" << p.x() << ", " << p.y() << ")");
      REQUIRE((got - p).norm() == Approx((expected - p).norm()).margin(1e-12));
      const std::optional<Eigen::Vector2d> on_grid = grid.nearestOnGrid(p);
      REQUIRE(on_grid.has_value() == grid.covers(p));
      if (on_grid) REQUIRE(*on_grid == got);
    }
    // Points on the lines themselves: the corner arcs, the circle, the line ends.
    for (const Eigen::Vector2d& p : {Eigen::Vector2d(11.0, 7.0), Eigen::Vector2d(0.0, 2.0),
                                     Eigen::Vector2d(8.75, 3.45), Eigen::Vector2d(0.0, 0.0)}) {
      CHECK(grid.distanceToNearestLine(p) == Approx(model.distanceToNearestLine(p)).margin(1e-12));
    }
  }
}

TEST_CASE("a nearest line grid needs a positive cell") {
  const FieldModel model(loadFieldSpec(test::sourcePath("scenes/fields/msl2023.json")));
  CHECK_THROWS_WITH(NearestLineGrid(model, 0.0), Catch::Contains("expected a cell > 0"));
}

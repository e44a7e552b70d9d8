#include <catch2/catch.hpp>

#include "omnipitch/localizer/localizer.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;

TEST_CASE("LocalizerOptions::check covers every stage's options and its own") {
  CHECK_NOTHROW(LocalizerOptions{}.check());
  LocalizerOptions o;
  o.canny.low_threshold = 200;  // above the high one
  CHECK_THROWS_WITH(o.check(), Contains("high_threshold"));
  o = {};
  o.fit.inlier_base_m = 0;
  CHECK_THROWS_WITH(o.check(), Contains("inlier_base_m"));
  o = {};
  o.lines.peaks_per_heading = 0;
  CHECK_THROWS_WITH(o.check(), Contains("peaks_per_heading"));
  o = {};
  o.min_inlier_fraction = 1.5;
  CHECK_THROWS_WITH(o.check(), Contains("min_inlier_fraction") && Contains("[0, 1]"));
  o = {};
  o.min_points_on_field = -1;
  CHECK_THROWS_WITH(o.check(), Contains("min_points_on_field"));
}

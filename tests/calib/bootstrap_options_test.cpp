// calib bootstrap's options: out of range is an error that names the option.

#include "omnipitch/calib/bootstrap.hpp"

#include <catch2/catch.hpp>

#include "omnipitch/common/error.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;

TEST_CASE("bootstrap options out of range are refused, naming the option") {
  CHECK_NOTHROW(BootstrapOptions().check());
  CHECK(BootstrapOptions().refine.rounds == 3);  // a start farther off than refine's
  BootstrapOptions o;
  o.polish_evaluations = 0;  // no polish: the grid's best law as it is
  CHECK_NOTHROW(o.check());
  o.polish_evaluations = -1;
  CHECK_THROWS_WITH(o.check(), Contains("polish_evaluations -1"));
  o = BootstrapOptions();
  o.polish_candidates = 0;
  CHECK_THROWS_WITH(o.check(), Contains("polish_candidates 0: expected 1 .. 10"));
  o = BootstrapOptions();
  o.localizer.fit.inlier_px = -2;
  CHECK_THROWS_WITH(o.check(), Contains("inlier_px"));
  o = BootstrapOptions();
  CHECK(o.min_height_m == 0.35);  // an MSL robot's mirror: on top of at most 0.8 m
  CHECK(o.max_height_m == 1.2);
  o.min_height_m = 1.5;
  CHECK_THROWS_WITH(o.check(), Contains("height 1.5 .. 1.2 m"));
  o = BootstrapOptions();
  CHECK(o.degree == kAutoDegree);  // chosen by the frames
  o.degree = 13;
  CHECK_THROWS_WITH(o.check(), Contains("degree 13: expected 2 .. 12, or 0"));
  o.degree = 12;
  CHECK_NOTHROW(o.check());
}

#include "omnipitch/mirror/mirror_spec.hpp"

#include <catch2/catch.hpp>

#include <limits>

#include "mirror_test_util.hpp"
#include "omnipitch/common/json_reader.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;

TEST_CASE("the default mirror loads and is ideal") {
  const MirrorSpec s = test::defaultMirror();
  CHECK(s.width == 1024);
  CHECK(s.height == 768);
  CHECK(s.mounting.isIdeal());
  REQUIRE_NOTHROW(s.check());
}

TEST_CASE("bad mirror parameters name the field and the value") {
  MirrorSpec s = test::defaultMirror();
  SECTION("a <= 0") {
    s.a_m = -0.01;
    REQUIRE_THROWS_WITH(s.check(), Contains("'a_m'") && Contains("-0.01"));
  }
  SECTION("NaN") {
    s.b_m = std::numeric_limits<double>::quiet_NaN();
    REQUIRE_THROWS_WITH(s.check(), Contains("'b_m'") && Contains("nan"));
  }
  SECTION("principal point outside the image") {
    s.cx = 1100;
    REQUIRE_THROWS_WITH(s.check(), Contains("'cx'") && Contains("1100"));
  }
  SECTION("camera below the floor") {
    s.viewpoint_height_m = 0.01;
    REQUIRE_THROWS_WITH(s.check(), Contains("viewpoint_height_m"));
  }
  SECTION("tilt beyond reason") {
    s.mounting.tilt_rad = 1.0;
    REQUIRE_THROWS_WITH(s.check(), Contains("tilt_deg"));
  }
}

TEST_CASE("bad mirror files name the file and the field") {
  nlohmann::json j = toJson(test::defaultMirror());
  REQUIRE_NOTHROW(mirrorSpecFromJson(j, "m.json"));
  SECTION("unknown key") {
    j["focal"] = 400;
    REQUIRE_THROWS_WITH(mirrorSpecFromJson(j, "m.json"), Contains("m.json") && Contains("'focal'"));
  }
  SECTION("bad value") {
    j["focal_px"] = 0;
    REQUIRE_THROWS_AS(mirrorSpecFromJson(j, "m.json"), SpecError);
    REQUIRE_THROWS_WITH(mirrorSpecFromJson(j, "m.json"),
                        Contains("m.json") && Contains("'focal_px'"));
  }
  SECTION("fractional image size") {
    j["width"] = 1024.5;
    REQUIRE_THROWS_WITH(mirrorSpecFromJson(j, "m.json"),
                        Contains("'width'") && Contains("integer"));
  }
}

TEST_CASE("mirror spec JSON round trip keeps the mounting") {
  MirrorSpec s = test::defaultMirror();
  s.mounting.tilt_rad = 0.01;
  s.mounting.tilt_azimuth_rad = 0.5;
  s.mounting.camera_offset_m = {0.001, -0.002, 0.0005};
  s.mounting.principal_offset_px = {1.5, -2.0};
  const MirrorSpec back = mirrorSpecFromJson(toJson(s), "round-trip");
  CHECK(back.mounting.tilt_rad == Approx(0.01).epsilon(1e-14));
  CHECK(back.mounting.tilt_azimuth_rad == Approx(0.5).epsilon(1e-14));
  CHECK((back.mounting.camera_offset_m - s.mounting.camera_offset_m).norm() < 1e-15);
  CHECK((back.mounting.principal_offset_px - s.mounting.principal_offset_px).norm() < 1e-15);
  CHECK_FALSE(back.mounting.isIdeal());
}

#include "omnipitch/field/field_spec.hpp"

#include <catch2/catch.hpp>

#include "omnipitch/common/json_reader.hpp"
#include "test_paths.hpp"

using Catch::Matchers::Contains;
using omnipitch::fieldSpecFromJson;
using omnipitch::loadFieldSpec;

TEST_CASE("the shipped field specs load with the rulebook numbers") {
  const auto msl = loadFieldSpec(omnipitch::test::sourcePath("scenes/fields/msl2023.json"));
  CHECK(msl.length_m == 22.0);
  CHECK(msl.width_m == 14.0);
  CHECK(msl.center_circle_radius_m == 2.0);
  CHECK(msl.penalty_area.width_m == 6.9);
  CHECK(msl.penalty_area.depth_m == 2.25);
  CHECK(msl.goal_area.width_m == 3.9);
  CHECK(msl.goal_area.depth_m == 0.75);
  CHECK(msl.corner_arc_radius_m == 0.75);
  CHECK(msl.penalty_mark_distance_m == 3.6);
  CHECK(msl.line_width_m == 0.125);

  const auto small =
      loadFieldSpec(omnipitch::test::sourcePath("scenes/fields/tournament18x12.json"));
  CHECK(small.length_m == 18.0);
  CHECK(small.width_m == 12.0);

  const auto paper = loadFieldSpec(omnipitch::test::sourcePath("scenes/fields/paper12x8.json"));
  CHECK(paper.length_m == 12.0);
  CHECK(paper.width_m == 8.0);
  CHECK(paper.center_circle_radius_m == 1.0);
}

TEST_CASE("bad field specs name the file and the field") {
  nlohmann::json j =
      omnipitch::toJson(loadFieldSpec(omnipitch::test::sourcePath("scenes/fields/msl2023.json")));
  REQUIRE_NOTHROW(fieldSpecFromJson(j, "f.json"));

  SECTION("unknown key") {
    j["center_circle_radius"] = 2.0;
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"), Contains("f.json") &&
                                                            Contains("'center_circle_radius'") &&
                                                            Contains("unknown"));
  }
  SECTION("negative size") {
    j["penalty_area"]["depth_m"] = -1.0;
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"),
                        Contains("f.json") && Contains("penalty_area.depth_m"));
  }
  SECTION("missing field") {
    j.erase("width_m");
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"),
                        Contains("'width_m'") && Contains("missing"));
  }
  SECTION("wrong type") {
    j["length_m"] = "22";
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"),
                        Contains("'length_m'") && Contains("number"));
  }
  SECTION("inconsistent sizes") {
    j["center_circle_radius_m"] = 8.0;
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"), Contains("center_circle_radius_m"));
  }
  SECTION("error type") {
    j["width_m"] = 0.0;
    REQUIRE_THROWS_AS(fieldSpecFromJson(j, "f.json"), omnipitch::SpecError);
  }
}

TEST_CASE("penalty arcs and markings: read, checked by name and written back") {
  const auto lab = loadFieldSpec(omnipitch::test::sourcePath("scenes/fields/lab6x4.json"));
  REQUIRE(lab.penalty_arc);
  CHECK(lab.penalty_arc->radius_m == 0.6);
  CHECK(lab.penalty_arc->center_from_goal_line_m == 0.8);
  CHECK(lab.center_circle_radius_m == 0.6);
  nlohmann::json j = omnipitch::toJson(lab);
  j["markings"] = {{{"from", {-1.0, 1.5}}, {"to", {1.0, 1.5}}}};
  const auto back = fieldSpecFromJson(j, "f.json");
  REQUIRE(back.markings.size() == 1);
  CHECK(back.markings[0].from_x_m == -1.0);
  CHECK(back.markings[0].to_y_m == 1.5);
  CHECK(omnipitch::toJson(back) == j);  // a round trip

  SECTION("an arc wholly inside the penalty area") {
    j["penalty_arc"]["center_from_goal_line_m"] = 0.1;
    j["penalty_arc"]["radius_m"] = 0.05;
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"),
                        Contains("f.json") && Contains("penalty_area.depth_m"));
  }
  SECTION("an arc reaching the center circle") {
    j["penalty_arc"]["radius_m"] = 1.7;
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"), Contains("center_circle_radius_m"));
  }
  SECTION("an unknown key in the arc") {
    j["penalty_arc"]["radius"] = 0.6;
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"),
                        Contains("penalty_arc.radius") && Contains("unknown"));
  }
  SECTION("a marking off the carpet") {
    j["markings"][0]["to"] = {9.0, 0.0};
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"),
                        Contains("markings[0]") && Contains("off the carpet"));
  }
  SECTION("run-off edges: read and written back, refused on the paint or off the run-off") {
    j["run_off_edges_m"] = {0.1, 0.35};
    const auto edges = fieldSpecFromJson(j, "f.json");
    CHECK(edges.run_off_edges_m == std::vector<double>{0.1, 0.35});
    CHECK(omnipitch::toJson(edges) == j);
    j["run_off_edges_m"] = {0.01};  // within the line's paint
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"),
                        Contains("f.json") && Contains("run_off_edges_m[0]"));
    j["run_off_edges_m"] = {0.2, 9.0};  // beyond border_m
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"),
                        Contains("run_off_edges_m[1]") && Contains("border_m"));
  }
  SECTION("a marking that is no pair of points") {
    j["markings"][0]["from"] = {1.0};
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"),
                        Contains("markings[0].from") && Contains("[X, Y]"));
  }
  SECTION("more markings than the renderer draws") {
    for (int i = 0; i < omnipitch::kMaxMarkings; ++i) j["markings"].push_back(j["markings"][0]);
    REQUIRE_THROWS_WITH(fieldSpecFromJson(j, "f.json"), Contains("at most 24"));
  }
}

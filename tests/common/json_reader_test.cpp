#include "omnipitch/common/json_reader.hpp"

#include <catch2/catch.hpp>

#include <fstream>

#include "test_paths.hpp"

using Catch::Matchers::Contains;
using omnipitch::JsonObjectReader;
using omnipitch::SpecError;

TEST_CASE("json reader names file and dotted field in every error") {
  const nlohmann::json j = nlohmann::json::parse(R"({"a": 1, "b": {"c": "x"}, "d": 2.5})");

  SECTION("missing key") {
    JsonObjectReader r(j, "spec.json");
    REQUIRE_THROWS_WITH(r.number("zz"),
                        Contains("spec.json") && Contains("'zz'") && Contains("missing"));
  }
  SECTION("wrong type inside a nested object") {
    JsonObjectReader r(j, "spec.json");
    JsonObjectReader b = r.object("b");
    REQUIRE_THROWS_WITH(b.number("c"),
                        Contains("spec.json: field 'b.c'") && Contains("expected a number"));
  }
  SECTION("integer field given a fraction") {
    JsonObjectReader r(j, "spec.json");
    REQUIRE_THROWS_WITH(r.integer("d"), Contains("'d'") && Contains("integer"));
  }
  SECTION("unknown keys are rejected by finish()") {
    JsonObjectReader r(j, "spec.json");
    r.number("a");
    r.object("b").string("c");
    REQUIRE_THROWS_AS(r.finish(), SpecError);
    REQUIRE_THROWS_WITH(r.finish(), Contains("'d'") && Contains("unknown key"));
    r.number("d");
    REQUIRE_NOTHROW(r.finish());
  }
  SECTION("defaults count as read") {
    JsonObjectReader r(j, "spec.json");
    r.number("a");
    r.object("b");
    r.number("d");
    CHECK(r.number("missing", 7.0) == 7.0);
    REQUIRE_NOTHROW(r.finish());
  }
}

TEST_CASE("json file errors name the file") {
  const auto dir = omnipitch::test::scratchDir("json_reader");
  REQUIRE_THROWS_WITH(omnipitch::readJsonFile((dir / "absent.json").string()),
                      Contains("absent.json") && Contains("cannot open"));
  const std::string broken = (dir / "broken.json").string();
  std::ofstream(broken) << "{\"a\": 1,,}";
  REQUIRE_THROWS_WITH(omnipitch::readJsonFile(broken),
                      Contains("broken.json") && Contains("malformed JSON"));
}

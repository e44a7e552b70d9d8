#include "omnipitch/field/field_spec.hpp"

#include <sstream>
#include <stdexcept>

#include "omnipitch/common/json_reader.hpp"

namespace omnipitch {
namespace {

void requirePositive(const char* field, double value) {
  if (!(value > 0.0)) {
    std::ostringstream s;
    s << "field '" << field << "' must be > 0, got " << value;
    throw std::invalid_argument(s.str());
  }
}

void requireBelow(const char* field, double value, const char* limit_name, double limit) {
  if (!(value < limit)) {
    std::ostringstream s;
    s << "field '" << field << "' = " << value << " must be smaller than " << limit_name << " = "
      << limit;
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

void FieldSpec::check() const {
  requirePositive("length_m", length_m);
  requirePositive("width_m", width_m);
  requirePositive("line_width_m", line_width_m);
  requirePositive("center_circle_radius_m", center_circle_radius_m);
  requirePositive("penalty_area.width_m", penalty_area.width_m);
  requirePositive("penalty_area.depth_m", penalty_area.depth_m);
  requirePositive("goal_area.width_m", goal_area.width_m);
  requirePositive("goal_area.depth_m", goal_area.depth_m);
  requirePositive("corner_arc_radius_m", corner_arc_radius_m);
  requirePositive("penalty_mark_distance_m", penalty_mark_distance_m);
  requirePositive("mark_diameter_m", mark_diameter_m);
  requirePositive("goal.width_m", goal.width_m);
  requirePositive("goal.depth_m", goal.depth_m);
  requirePositive("goal.height_m", goal.height_m);
  if (!(border_m >= 0.0)) throw std::invalid_argument("field 'border_m' must be >= 0");
  requireBelow("width_m", width_m, "length_m", length_m);
  requireBelow("center_circle_radius_m", center_circle_radius_m, "width_m / 2", width_m / 2);
  requireBelow("penalty_area.width_m", penalty_area.width_m, "width_m", width_m);
  requireBelow("penalty_area.depth_m", penalty_area.depth_m,
               "length_m / 2 - center_circle_radius_m", length_m / 2 - center_circle_radius_m);
  requireBelow("goal_area.width_m", goal_area.width_m, "penalty_area.width_m",
               penalty_area.width_m);
  requireBelow("goal_area.depth_m", goal_area.depth_m, "penalty_area.depth_m",
               penalty_area.depth_m);
  requireBelow("penalty_mark_distance_m", penalty_mark_distance_m, "length_m / 2", length_m / 2);
  requireBelow("goal.width_m", goal.width_m, "width_m", width_m);
  requireBelow("corner_arc_radius_m", corner_arc_radius_m, "width_m / 2 - penalty_area.width_m / 2",
               width_m / 2 - penalty_area.width_m / 2);
}

FieldSpec fieldSpecFromJson(const nlohmann::json& json, const std::string& source) {
  JsonObjectReader r(json, source);
  FieldSpec s;
  s.name = r.string("name");
  s.length_m = r.number("length_m");
  s.width_m = r.number("width_m");
  s.line_width_m = r.number("line_width_m");
  s.center_circle_radius_m = r.number("center_circle_radius_m");
  {
    JsonObjectReader p = r.object("penalty_area");
    s.penalty_area = {p.number("width_m"), p.number("depth_m")};
    p.finish();
  }
  {
    JsonObjectReader g = r.object("goal_area");
    s.goal_area = {g.number("width_m"), g.number("depth_m")};
    g.finish();
  }
  s.corner_arc_radius_m = r.number("corner_arc_radius_m");
  s.penalty_mark_distance_m = r.number("penalty_mark_distance_m");
  s.mark_diameter_m = r.number("mark_diameter_m", s.mark_diameter_m);
  if (r.has("goal")) {
    JsonObjectReader g = r.object("goal");
    s.goal.width_m = g.number("width_m");
    s.goal.depth_m = g.number("depth_m");
    s.goal.height_m = g.number("height_m");
    g.finish();
  }
  s.border_m = r.number("border_m", s.border_m);
  r.finish();
  checkSpec(s, source);
  return s;
}

FieldSpec loadFieldSpec(const std::string& path) {
  return fieldSpecFromJson(readJsonFile(path), path);
}

nlohmann::json toJson(const FieldSpec& s) {
  return {
      {"name", s.name},
      {"length_m", s.length_m},
      {"width_m", s.width_m},
      {"line_width_m", s.line_width_m},
      {"center_circle_radius_m", s.center_circle_radius_m},
      {"penalty_area", {{"width_m", s.penalty_area.width_m}, {"depth_m", s.penalty_area.depth_m}}},
      {"goal_area", {{"width_m", s.goal_area.width_m}, {"depth_m", s.goal_area.depth_m}}},
      {"corner_arc_radius_m", s.corner_arc_radius_m},
      {"penalty_mark_distance_m", s.penalty_mark_distance_m},
      {"mark_diameter_m", s.mark_diameter_m},
      {"goal",
       {{"width_m", s.goal.width_m}, {"depth_m", s.goal.depth_m}, {"height_m", s.goal.height_m}}},
      {"border_m", s.border_m}};
}

}  // namespace omnipitch

#include "omnipitch/field/field_spec.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include "omnipitch/common/json_reader.hpp"

namespace omnipitch {
namespace {

void requirePositive(const char* field, double value) {
  if (!(value > 0.0)) {
    std::ostringstream s;
    s << "field '" << field << "' must be > 0, got " << value;
    throw InputError(s.str());
  }
}

void requireBelow(const char* field, double value, const char* limit_name, double limit) {
  if (!(value < limit)) {
    std::ostringstream s;
    s << "field '" << field << "' = " << value << " must be smaller than " << limit_name << " = "
      << limit;
    throw InputError(s.str());
  }
}

// The penalty arc: part of its circle inside the area, part outside (the arc), short of
// the center circle.
void checkPenaltyArc(const FieldSpec& f) {
  const PenaltyArcSpec& a = *f.penalty_arc;
  requirePositive("penalty_arc.radius_m", a.radius_m);
  requirePositive("penalty_arc.center_from_goal_line_m", a.center_from_goal_line_m);
  // Part of the circle inside the area, part outside: the arc is the part outside.
  requireBelow("penalty_arc.center_from_goal_line_m - penalty_arc.radius_m",
               a.center_from_goal_line_m - a.radius_m, "penalty_area.depth_m",
               f.penalty_area.depth_m);
  requireBelow("penalty_area.depth_m", f.penalty_area.depth_m,
               "penalty_arc.center_from_goal_line_m + penalty_arc.radius_m",
               a.center_from_goal_line_m + a.radius_m);
  requireBelow("penalty_arc.center_from_goal_line_m + penalty_arc.radius_m",
               a.center_from_goal_line_m + a.radius_m, "length_m / 2 - center_circle_radius_m",
               f.length_m / 2 - f.center_circle_radius_m);
  requireBelow("penalty_arc.radius_m", a.radius_m, "width_m / 2", f.width_m / 2);
}

// The run-off's edges: beyond the paint, on the run-off.
void checkRunOffEdges(const FieldSpec& f) {
  if (f.run_off_edges_m.size() > 4) {
    throw InputError("field 'run_off_edges_m' holds " + std::to_string(f.run_off_edges_m.size()) +
                     " edges: at most 4");
  }
  for (std::size_t i = 0; i < f.run_off_edges_m.size(); ++i) {
    const double d = f.run_off_edges_m[i];
    if (!(d > f.line_width_m / 2) || !(d <= f.border_m)) {
      throw InputError(
          "field 'run_off_edges_m[" + std::to_string(i) + "]' = " + std::to_string(d) +
          ": expected beyond the line's paint (> " + std::to_string(f.line_width_m / 2) +
          " m) and on the run-off (<= border_m = " + std::to_string(f.border_m) + " m)");
    }
  }
}

// The f.markings: finite, on the carpet, no shorter than a line is wide.
void checkMarkings(const FieldSpec& f) {
  if (f.markings.size() > static_cast<std::size_t>(kMaxMarkings)) {
    throw InputError("field 'markings' holds " + std::to_string(f.markings.size()) +
                     " lines, at most " + std::to_string(kMaxMarkings) +
                     " expected (the renderer draws 48 straight lines)");
  }
  for (std::size_t i = 0; i < f.markings.size(); ++i) {
    const MarkingSpec& m = f.markings[i];
    const std::string at = "markings[" + std::to_string(i) + "]";
    for (const double v : {m.from_x_m, m.from_y_m, m.to_x_m, m.to_y_m}) {
      if (!std::isfinite(v)) throw InputError("field '" + at + "': a coordinate is not finite");
    }
    const double hx = f.length_m / 2 + f.border_m, hy = f.width_m / 2 + f.border_m;
    for (const auto& [x, y] : {std::pair{m.from_x_m, m.from_y_m}, std::pair{m.to_x_m, m.to_y_m}}) {
      if (std::abs(x) > hx || std::abs(y) > hy) {
        std::ostringstream s;
        s << "field '" << at << "': (" << x << ", " << y << ") lies off the carpet (|x| <= " << hx
          << ", |y| <= " << hy << " m)";
        throw InputError(s.str());
      }
    }
    if (std::hypot(m.to_x_m - m.from_x_m, m.to_y_m - m.from_y_m) < f.line_width_m) {
      throw InputError("field '" + at + "': shorter than the line width");
    }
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
  if (!(border_m >= 0.0)) throw InputError("field 'border_m' must be >= 0");
  // Bounds: the localizer's nearest-line grid has a cell per 10 cm of the field and its
  // surroundings (a 4000 x 2000 m spec asked for 8e8 cells); a football pitch is 105 m.
  requireBelow("length_m", length_m, "the largest field", kMaxFieldLengthM);
  requireBelow("border_m", border_m, "the largest border", kMaxFieldBorderM);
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
  if (penalty_arc) checkPenaltyArc(*this);
  checkRunOffEdges(*this);
  checkMarkings(*this);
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
  if (r.has("penalty_arc")) {
    JsonObjectReader a = r.object("penalty_arc");
    s.penalty_arc = PenaltyArcSpec{a.number("radius_m"), a.number("center_from_goal_line_m")};
    a.finish();
  }
  if (r.has("run_off_edges_m")) s.run_off_edges_m = r.numbers("run_off_edges_m");
  if (r.has("markings")) {
    const nlohmann::json& list = r.raw("markings");
    if (!list.is_array())
      r.fail("markings", "expected a list of {\"from\": [X, Y], \"to\": [X, Y]}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      JsonObjectReader m(list[i], source, "markings[" + std::to_string(i) + "]");
      const std::vector<double> from = m.numbers("from"), to = m.numbers("to");
      if (from.size() != 2) m.fail("from", "expected [X, Y] in metres");
      if (to.size() != 2) m.fail("to", "expected [X, Y] in metres");
      m.finish();
      s.markings.push_back({from[0], from[1], to[0], to[1]});
    }
  }
  r.finish();
  checkSpec(s, source);
  return s;
}

bool withinSurroundings(const FieldSpec& spec, const Eigen::Vector2d& p) {
  return std::abs(p.x()) <= spec.length_m / 2 + spec.border_m &&
         std::abs(p.y()) <= spec.width_m / 2 + spec.border_m;
}

FieldSpec loadFieldSpec(const std::string& path) {
  return fieldSpecFromJson(readJsonFile(path), path);
}

nlohmann::json toJson(const FieldSpec& s) {
  nlohmann::json j = {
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
  if (s.penalty_arc) {
    j["penalty_arc"] = {{"radius_m", s.penalty_arc->radius_m},
                        {"center_from_goal_line_m", s.penalty_arc->center_from_goal_line_m}};
  }
  if (!s.run_off_edges_m.empty()) j["run_off_edges_m"] = s.run_off_edges_m;
  if (!s.markings.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const MarkingSpec& m : s.markings)
      list.push_back({{"from", {m.from_x_m, m.from_y_m}}, {"to", {m.to_x_m, m.to_y_m}}});
    j["markings"] = list;
  }
  return j;
}

}  // namespace omnipitch

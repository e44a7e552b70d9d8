#pragma once
// The dimensions of a soccer field, as data (scenes/fields/*.json).
//
// Lengths are metres between line centerlines; the line model (field_model.hpp) paints
// each line `line_width_m` wide around its centerline. Field frame: origin at the center
// spot, x along the long axis towards the positive goal, y to the left, z up.
//
//            +y
//   +-------------+-------------+        length_m along x, width_m along y
//   |--+          |          +--|        penalty area: width_m along the goal line,
//   |  |-+      / | \      +-|  |                      depth_m into the field
//   |  | |  .  |  o  |  .  | |  | -> +x  goal area: the same, smaller
//   |  |-+      \ | /      +-|  |        penalty mark: distance_m from the goal line
//   |--+          |          +--|        corner arcs of corner_arc_radius_m
//   +-------------+-------------+
//
// Optional, for fields that have them: a penalty arc ("D") in front of each penalty area,
// the part of a circle outside the area, centered on the x axis `center_from_goal_line_m`
// from the goal line (a semicircle when that is the area's depth); and extra straight
// markings, each drawn where it is given (not mirrored).

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace omnipitch {

struct AreaSpec {
  double width_m = 0.0;  // along the goal line
  double depth_m = 0.0;  // from the goal line into the field
};

struct GoalSpec {
  double width_m = 2.4;   // inner width between the posts
  double depth_m = 0.6;   // behind the goal line
  double height_m = 1.0;  // inner height under the crossbar
};

struct PenaltyArcSpec {
  double radius_m = 0.0;
  double center_from_goal_line_m = 0.0;  // along the x axis, into the field
};

/// A straight marking between two field points (metres, field frame).
struct MarkingSpec {
  double from_x_m = 0.0, from_y_m = 0.0;
  double to_x_m = 0.0, to_y_m = 0.0;
};

/// The most extra markings a field spec may hold: the renderer draws 48 straight lines
/// and a field has 17 of its own.
constexpr int kMaxMarkings = 24;
/// The largest field a spec may describe, and its largest border (scenes/README.md).
constexpr double kMaxFieldLengthM = 120.0;
constexpr double kMaxFieldBorderM = 20.0;

struct FieldSpec {
  std::string name;
  double length_m = 22.0;               // goal line to goal line
  double width_m = 14.0;                // touch line to touch line
  double line_width_m = 0.125;          // painted width of every line
  double center_circle_radius_m = 2.0;  // to the circle's centerline
  AreaSpec penalty_area{6.9, 2.25};
  AreaSpec goal_area{3.9, 0.75};
  double corner_arc_radius_m = 0.75;
  double penalty_mark_distance_m = 3.6;  // from the goal line to the mark's center
  double mark_diameter_m = 0.15;         // penalty marks and the center spot
  GoalSpec goal;
  double border_m = 1.5;  // run-off floor outside the lines (carpet beyond the touch lines)
  std::optional<PenaltyArcSpec> penalty_arc;
  std::vector<MarkingSpec> markings;
  // Straight edges a lab has on its run-off, all around the field: each this far beyond
  // the outer lines' centerlines, metres (the carpet's edge, tape). No paint to fit, but
  // the localizer expects their edges there instead of counting them against a pose.
  std::vector<double> run_off_edges_m;

  /// Throws InputError naming the first field that is out of range.
  void check() const;
};

/// Builds a FieldSpec from JSON; unknown keys and bad values throw SpecError naming
/// `source` and the field.
/// Whether a floor point (field frame) lies on the field's surroundings: the outer lines
/// plus border_m, where a scene's poses must stay.
bool withinSurroundings(const FieldSpec& spec, const Eigen::Vector2d& p);

FieldSpec fieldSpecFromJson(const nlohmann::json& json, const std::string& source);
FieldSpec loadFieldSpec(const std::string& path);
nlohmann::json toJson(const FieldSpec& spec);

}  // namespace omnipitch

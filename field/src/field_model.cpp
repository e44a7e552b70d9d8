#include "omnipitch/field/field_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "omnipitch/field/pose2.hpp"

namespace omnipitch {
namespace {

Eigen::Vector2d closestOnArc(const Arc& arc, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - arc.center;
  const auto at = [&](double angle) -> Eigen::Vector2d {
    return arc.center + arc.radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  };
  // At the center every point of a full circle is nearest; take the one at angle 0.
  if (d.norm() == 0.0) return at(arc.start_rad);
  if (arc.sweep_rad >= 2.0 * M_PI) return closestOnCircle(arc.center, arc.radius_m, p);
  // Angle of p measured from the arc's start, in [0, 2 pi).
  double phi = std::atan2(d.y(), d.x()) - arc.start_rad;
  phi -= 2.0 * M_PI * std::floor(phi / (2.0 * M_PI));
  if (phi <= arc.sweep_rad) return closestOnCircle(arc.center, arc.radius_m, p);
  const Eigen::Vector2d first = at(arc.start_rad), last = at(arc.start_rad + arc.sweep_rad);
  return (first - p).squaredNorm() <= (last - p).squaredNorm() ? first : last;
}

}  // namespace

const char* lineKindName(LineKind kind) {
  switch (kind) {
    case LineKind::kTouchLine:
      return "touch_line";
    case LineKind::kGoalLine:
      return "goal_line";
    case LineKind::kCenterLine:
      return "center_line";
    case LineKind::kCenterCircle:
      return "center_circle";
    case LineKind::kPenaltyArea:
      return "penalty_area";
    case LineKind::kGoalArea:
      return "goal_area";
    case LineKind::kCornerArc:
      return "corner_arc";
    case LineKind::kPenaltyMark:
      return "penalty_mark";
    case LineKind::kCenterMark:
      return "center_mark";
    case LineKind::kPenaltyArc:
      return "penalty_arc";
    case LineKind::kMarking:
      return "marking";
  }
  return "unknown";
}

Eigen::Vector2d closestCenterlinePoint(const LineElement& element, const Eigen::Vector2d& p) {
  if (const auto* s = std::get_if<Segment>(&element.shape)) return closestOnSegment(s->a, s->b, p);
  if (const auto* a = std::get_if<Arc>(&element.shape)) return closestOnArc(*a, p);
  return std::get<Disk>(element.shape).center;
}

double distanceToCenterline(const LineElement& element, const Eigen::Vector2d& p) {
  return (closestCenterlinePoint(element, p) - p).norm();
}

double distanceToPaint(const LineElement& element, const Eigen::Vector2d& p, double line_width_m) {
  if (const auto* disk = std::get_if<Disk>(&element.shape)) {
    return std::max(0.0, (disk->center - p).norm() - disk->radius_m);
  }
  if (const auto* s = std::get_if<Segment>(&element.shape)) {
    // A straight line is painted as a rectangle reaching half a width past its ends, so
    // that lines meeting at a corner fill it square, as on a real field.
    const double len = (s->b - s->a).norm();
    const Eigen::Vector2d dir =
        len > 0.0 ? Eigen::Vector2d((s->b - s->a) / len) : Eigen::Vector2d::UnitX();
    const Eigen::Vector2d d = p - 0.5 * (s->a + s->b);
    const double along = std::max(0.0, std::abs(d.dot(dir)) - 0.5 * (len + line_width_m));
    const double across =
        std::max(0.0, std::abs(d.x() * dir.y() - d.y() * dir.x()) - 0.5 * line_width_m);
    return std::hypot(along, across);
  }
  return std::max(0.0, distanceToCenterline(element, p) - 0.5 * line_width_m);
}

FieldModel::FieldModel(const FieldSpec& spec) : spec_(spec) {
  spec_.check();
  const double hl = spec.length_m / 2;
  const double hw = spec.width_m / 2;
  const auto segment = [this](LineKind kind, double ax, double ay, double bx, double by) {
    elements_.push_back({kind, Segment{{ax, ay}, {bx, by}}});
  };

  segment(LineKind::kTouchLine, -hl, hw, hl, hw);
  segment(LineKind::kTouchLine, -hl, -hw, hl, -hw);
  segment(LineKind::kGoalLine, hl, -hw, hl, hw);
  segment(LineKind::kGoalLine, -hl, -hw, -hl, hw);
  segment(LineKind::kCenterLine, 0, -hw, 0, hw);
  elements_.push_back(
      {LineKind::kCenterCircle, Arc{{0, 0}, spec.center_circle_radius_m, 0.0, 2.0 * M_PI}});

  // Both penalty and goal areas: a box on each goal line, open towards the goal line.
  for (const double side : {1.0, -1.0}) {
    for (const auto& [kind, area] : {std::pair{LineKind::kPenaltyArea, spec.penalty_area},
                                     std::pair{LineKind::kGoalArea, spec.goal_area}}) {
      const double x_goal = side * hl;
      const double x_front = side * (hl - area.depth_m);
      const double hy = area.width_m / 2;
      segment(kind, x_goal, hy, x_front, hy);
      segment(kind, x_front, hy, x_front, -hy);
      segment(kind, x_front, -hy, x_goal, -hy);
    }
  }

  // Corner arcs: quarter circles centered on the corners, bulging into the field.
  for (const double sx : {1.0, -1.0}) {
    for (const double sy : {1.0, -1.0}) {
      // The quarter turn between the two inward directions (-sx, 0) and (0, -sy),
      // started from whichever of them the other follows counter-clockwise.
      const double along_x = std::atan2(0.0, -sx);
      const double along_y = std::atan2(-sy, 0.0);
      const double start = wrapAngle(along_y - along_x) > 0 ? along_x : along_y;
      elements_.push_back({LineKind::kCornerArc,
                           Arc{{sx * hl, sy * hw}, spec.corner_arc_radius_m, start, M_PI / 2}});
    }
  }

  if (spec.penalty_arc) {
    // The circle's part beyond the area's front line, towards the field's center.
    const PenaltyArcSpec& a = *spec.penalty_arc;
    const double k = (a.center_from_goal_line_m - spec.penalty_area.depth_m) / a.radius_m;
    const double half_inside = std::acos(k);  // the part inside, about the goal's direction
    for (const double side : {1.0, -1.0}) {
      const Eigen::Vector2d center(side * (hl - a.center_from_goal_line_m), 0.0);
      const double towards_goal = side > 0 ? 0.0 : M_PI;
      elements_.push_back(
          {LineKind::kPenaltyArc,
           Arc{center, a.radius_m, towards_goal + half_inside, 2.0 * M_PI - 2.0 * half_inside}});
    }
  }
  for (const MarkingSpec& m : spec.markings)
    segment(LineKind::kMarking, m.from_x_m, m.from_y_m, m.to_x_m, m.to_y_m);

  const double mark_r = spec.mark_diameter_m / 2;
  for (const double side : {1.0, -1.0}) {
    elements_.push_back(
        {LineKind::kPenaltyMark, Disk{{side * (hl - spec.penalty_mark_distance_m), 0.0}, mark_r}});
  }
  elements_.push_back({LineKind::kCenterMark, Disk{{0.0, 0.0}, mark_r}});
}

double FieldModel::distanceToNearestLine(const Eigen::Vector2d& p_in_field) const {
  return (nearestCenterlinePoint(p_in_field) - p_in_field).norm();
}

Eigen::Vector2d FieldModel::nearestCenterlinePoint(const Eigen::Vector2d& p_in_field) const {
  Eigen::Vector2d best = p_in_field;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const LineElement& e : elements_) {
    const Eigen::Vector2d q = closestCenterlinePoint(e, p_in_field);
    const double d2 = (q - p_in_field).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = q;
    }
  }
  return best;
}

double FieldModel::distanceToNearestPaint(const Eigen::Vector2d& p_in_field) const {
  return distanceToPaint(elements_[nearestElement(p_in_field)], p_in_field, spec_.line_width_m);
}

std::size_t FieldModel::nearestElement(const Eigen::Vector2d& p_in_field) const {
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    const double d = distanceToPaint(elements_[i], p_in_field, spec_.line_width_m);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

}  // namespace omnipitch

#pragma once
// The painted lines of a field as geometry: straight segments, circular arcs and disks
// (the marks), each painted `line_width` wide around its centerline (disks are filled).
// Built from a FieldSpec; coordinates in the field frame (metres, see field_spec.hpp).

#include <Eigen/Core>

#include <algorithm>
#include <string>
#include <variant>
#include <vector>

#include "omnipitch/field/field_spec.hpp"

namespace omnipitch {

enum class LineKind {
  kTouchLine,
  kGoalLine,
  kCenterLine,
  kCenterCircle,
  kPenaltyArea,
  kGoalArea,
  kCornerArc,
  kPenaltyMark,
  kCenterMark,
  kPenaltyArc,  // optional (FieldSpec::penalty_arc)
  kMarking,     // optional (FieldSpec::markings)
};

/// "touch_line", "center_circle", ...
const char* lineKindName(LineKind kind);

struct Segment {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
};

/// The arc of points center + radius (cos phi, sin phi), phi in [start, start + sweep].
struct Arc {
  Eigen::Vector2d center;
  double radius_m;
  double start_rad;
  double sweep_rad;  // > 0, counter-clockwise; 2 pi for a full circle
};

/// A filled disk (a mark); its painted area is the disk itself.
struct Disk {
  Eigen::Vector2d center;
  double radius_m;
};

struct LineElement {
  LineKind kind;
  std::variant<Segment, Arc, Disk> shape;
};

/// The point of the segment from `a` to `b` nearest to `p` (inline: the localizer's model
/// fit asks it some ten thousand times a frame).
inline Eigen::Vector2d closestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                        const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + u * ab;
}

/// The point of the circle about `center` nearest to `p`, for a `p` off the center.
inline Eigen::Vector2d closestOnCircle(const Eigen::Vector2d& center, double radius_m,
                                       const Eigen::Vector2d& p) {
  return center + radius_m * (p - center).normalized();
}

/// The point of the element's centerline nearest to `p`; for a disk, its center.
Eigen::Vector2d closestCenterlinePoint(const LineElement& element, const Eigen::Vector2d& p);
/// Distance (metres) from `p` to the element's centerline; for a disk, to its center.
double distanceToCenterline(const LineElement& element, const Eigen::Vector2d& p);
/// Distance (metres) from `p` to the element's painted area; 0 on the paint. Straight
/// lines are painted half a width past their ends (square corners), arcs around their
/// centerline, disks filled.
double distanceToPaint(const LineElement& element, const Eigen::Vector2d& p, double line_width_m);

class FieldModel {
 public:
  explicit FieldModel(const FieldSpec& spec);

  const FieldSpec& spec() const { return spec_; }
  double lineWidth() const { return spec_.line_width_m; }
  /// Every painted element; the index is a stable id (the renderer draws ids from it).
  const std::vector<LineElement>& elements() const { return elements_; }

  /// Distance (metres) from `p_in_field` to the nearest line centerline (marks count as
  /// their center points). This is the distance that a localizer's model fit scores.
  double distanceToNearestLine(const Eigen::Vector2d& p_in_field) const;
  /// The nearest point of any line's centerline (a mark's center point for the marks).
  Eigen::Vector2d nearestCenterlinePoint(const Eigen::Vector2d& p_in_field) const;
  /// Distance (metres) from `p_in_field` to the nearest paint; 0 on a line.
  double distanceToNearestPaint(const Eigen::Vector2d& p_in_field) const;
  /// Index into elements() of the element whose paint is nearest (ties: the lower index).
  std::size_t nearestElement(const Eigen::Vector2d& p_in_field) const;

 private:
  FieldSpec spec_;
  std::vector<LineElement> elements_;
};

}  // namespace omnipitch

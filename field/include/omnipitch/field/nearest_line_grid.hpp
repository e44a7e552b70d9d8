#pragma once
// The nearest line centerline of a field model, fast: a grid over the field and its
// surroundings lists for each cell the few elements that can be nearest to some point of
// the cell, so a query measures those instead of every element. Exact: an element e can
// be nearest somewhere in a cell only if its distance from the cell's center is at most
// the smallest one plus the cell's diagonal (each distance changes by at most half the
// diagonal across the cell). Outside the grid it asks the model itself.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "omnipitch/field/field_model.hpp"

namespace omnipitch {

class NearestLineGrid {
 public:
  /// Covers the field, its border and `margin_m` more on every side, in cells of `cell_m`.
  explicit NearestLineGrid(const FieldModel& model, double cell_m = 0.1, double margin_m = 2.0);

  const FieldModel& model() const { return model_; }

  /// Whether `p_in_field` lies on the grid; a point off it is more than the field's
  /// border plus the margin from every line.
  bool covers(const Eigen::Vector2d& p_in_field) const { return cellOf(p_in_field) >= 0; }
  /// The nearest point of any line's centerline: FieldModel::nearestCenterlinePoint.
  Eigen::Vector2d nearestCenterlinePoint(const Eigen::Vector2d& p_in_field) const;
  /// The same for a point on the grid, none for one off it: covers() and the query in one.
  std::optional<Eigen::Vector2d> nearestOnGrid(const Eigen::Vector2d& p_in_field) const {
    const std::uint64_t entry = cellEntry(p_in_field);
    if (entry == kOffGridEntry) return std::nullopt;
    return nearestInCell(entry, p_in_field);
  }
  /// nearestOnGrid in two steps, for many points: what the grid holds for a point's cell
  /// (kOffGridEntry off the grid), then the nearest point among that cell's candidates. A
  /// caller that looks up a batch of points' cells before it measures any lets the
  /// lookups' cache misses overlap: the model fit's points fall in cells all over a grid
  /// (240 kB for an MSL field) that the frame's Canny has evicted, and one at a time they
  /// made the hypotheses' scoring 3 times slower than on a warm grid. Inline: the model fit asks
  /// them some ten thousand times a frame.
  static constexpr std::uint64_t kOffGridEntry = ~std::uint64_t{0};
  std::uint64_t cellEntry(const Eigen::Vector2d& p_in_field) const {
    const std::ptrdiff_t cell = cellOf(p_in_field);
    return cell < 0 ? kOffGridEntry : cells_[static_cast<std::size_t>(cell)];
  }
  Eigen::Vector2d nearestInCell(std::uint64_t entry, const Eigen::Vector2d& p_in_field) const {
    const std::uint32_t word = static_cast<std::uint32_t>(entry);
    const std::uint32_t count = word >> 24;
    const std::uint8_t* more = count > kInline ? &overflow_[word & 0xffffffu] : nullptr;
    Eigen::Vector2d best = p_in_field;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::uint32_t k = 0; k < count; ++k) {
      const std::uint32_t e = more ? more[k] : (word >> (8 * k)) & 0xffu;
      const Eigen::Vector2d q = closest(e, p_in_field);
      const double d2 = (q - p_in_field).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = q;
      }
    }
    return best;
  }
  /// FieldModel::distanceToNearestLine.
  double distanceToNearestLine(const Eigen::Vector2d& p_in_field) const {
    return (nearestCenterlinePoint(p_in_field) - p_in_field).norm();
  }

 private:
  static constexpr std::uint32_t kInline = 3;  // element indices a cell's word holds itself

  // The cell of a point, row-major; -1 off the grid.
  std::ptrdiff_t cellOf(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d g = (p - origin_) / cell_m_;
    if (!(g.x() >= 0 && g.y() >= 0 && g.x() < nx_ && g.y() < ny_)) return -1;
    return static_cast<std::ptrdiff_t>(g.y()) * nx_ + static_cast<std::ptrdiff_t>(g.x());
  }
  // An element as a query measures it: a straight segment's ends, or a full circle's
  // center and radius, inline (all but the corner and penalty arcs and the marks), so
  // the common cases need neither the variant nor a call.
  struct Shape {
    enum Kind : std::uint8_t { kSegment, kCircle, kOther } kind;
    Eigen::Vector2d a, b;  // a segment's ends; a circle's center in a
    double radius_m;       // a circle's
  };

  // The point closestCenterlinePoint(model_.elements()[e], p) gives, the same bits.
  Eigen::Vector2d closest(std::uint32_t e, const Eigen::Vector2d& p) const {
    const Shape& shape = shapes_[e];
    if (shape.kind == Shape::kSegment) return closestOnSegment(shape.a, shape.b, p);
    if (shape.kind == Shape::kCircle && p != shape.a)
      return closestOnCircle(shape.a, shape.radius_m, p);
    return closestCenterlinePoint(model_.elements()[e], p);
  }

  FieldModel model_;
  Eigen::Vector2d origin_;  // the grid's lower-left corner, field frame
  double cell_m_;
  int nx_ = 0, ny_ = 0;
  // Per cell, its candidates' element indices in one word, so that a query makes one
  // memory access before the shapes (which stay in the cache): the count in the top byte;
  // up to 3 indices in the low bytes (99.9 % of the cells of an MSL field), else the low
  // 24 bits are where they start in overflow_.
  std::vector<std::uint32_t> cells_;
  std::vector<std::uint8_t> overflow_;
  std::vector<Shape> shapes_;  // per element
};

}  // namespace omnipitch

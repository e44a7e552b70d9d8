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
  std::optional<Eigen::Vector2d> nearestOnGrid(const Eigen::Vector2d& p_in_field) const;
  /// FieldModel::distanceToNearestLine.
  double distanceToNearestLine(const Eigen::Vector2d& p_in_field) const {
    return (nearestCenterlinePoint(p_in_field) - p_in_field).norm();
  }

 private:
  // The cell of a point, row-major; -1 off the grid.
  std::ptrdiff_t cellOf(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d g = (p - origin_) / cell_m_;
    if (!(g.x() >= 0 && g.y() >= 0 && g.x() < nx_ && g.y() < ny_)) return -1;
    return static_cast<std::ptrdiff_t>(g.y()) * nx_ + static_cast<std::ptrdiff_t>(g.x());
  }
  // An element as a query measures it: a straight segment's ends inline (all but the
  // arcs and marks), so the common case needs neither the variant nor a call.
  struct Shape {
    bool segment;
    Eigen::Vector2d a, b;
  };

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

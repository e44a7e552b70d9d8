#pragma once
// The nearest line centerline of a field model, fast: a grid over the field and its
// surroundings lists for each cell the few elements that can be nearest to some point of
// the cell, so a query measures those instead of every element. Exact: an element e can
// be nearest somewhere in a cell only if its distance from the cell's center is at most
// the smallest one plus the cell's diagonal (each distance changes by at most half the
// diagonal across the cell). Outside the grid it asks the model itself.

#include <Eigen/Core>

#include <cstdint>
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
  bool covers(const Eigen::Vector2d& p_in_field) const {
    const Eigen::Vector2d g = (p_in_field - origin_) / cell_m_;
    return g.x() >= 0 && g.y() >= 0 && g.x() < nx_ && g.y() < ny_;
  }
  /// The nearest point of any line's centerline: FieldModel::nearestCenterlinePoint.
  Eigen::Vector2d nearestCenterlinePoint(const Eigen::Vector2d& p_in_field) const;
  /// FieldModel::distanceToNearestLine.
  double distanceToNearestLine(const Eigen::Vector2d& p_in_field) const {
    return (nearestCenterlinePoint(p_in_field) - p_in_field).norm();
  }

 private:
  FieldModel model_;
  Eigen::Vector2d origin_;  // the grid's lower-left corner, field frame
  double cell_m_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> first_;    // per cell, into elements_; one more at the end
  std::vector<std::uint8_t> elements_;  // element indices, cell after cell
};

}  // namespace omnipitch

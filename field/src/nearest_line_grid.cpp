#include "omnipitch/field/nearest_line_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <variant>

#include "omnipitch/common/error.hpp"

namespace omnipitch {

NearestLineGrid::NearestLineGrid(const FieldModel& model, double cell_m, double margin_m)
    : model_(model), cell_m_(cell_m) {
  if (!(cell_m > 0) || !(margin_m >= 0))
    throw InputError("nearest line grid: cell " + std::to_string(cell_m) + " m, margin " +
                     std::to_string(margin_m) + " m: expected a cell > 0 and a margin >= 0");
  if (model.elements().size() > 255)
    throw InputError("nearest line grid: more than 255 field elements");
  const FieldSpec& f = model.spec();
  const Eigen::Vector2d half(f.length_m / 2 + f.border_m + margin_m,
                             f.width_m / 2 + f.border_m + margin_m);
  origin_ = -half;
  nx_ = static_cast<int>(std::ceil(2 * half.x() / cell_m));
  ny_ = static_cast<int>(std::ceil(2 * half.y() / cell_m));
  const double diagonal = std::sqrt(2.0) * cell_m;
  const std::size_t n = model.elements().size();
  std::vector<double> d(n);
  cells_.reserve(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
  std::vector<std::uint8_t> candidates;
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) {
      const Eigen::Vector2d c = origin_ + cell_m * Eigen::Vector2d(ix + 0.5, iy + 0.5);
      for (std::size_t e = 0; e < n; ++e) d[e] = distanceToCenterline(model.elements()[e], c);
      const double limit = *std::min_element(d.begin(), d.end()) + diagonal;
      candidates.clear();
      for (std::size_t e = 0; e < n; ++e) {
        if (d[e] <= limit) candidates.push_back(static_cast<std::uint8_t>(e));
      }
      std::uint32_t word = static_cast<std::uint32_t>(candidates.size()) << 24;
      if (candidates.size() <= kInline) {
        for (std::size_t i = 0; i < candidates.size(); ++i)
          word |= static_cast<std::uint32_t>(candidates[i]) << (8 * i);
      } else {
        if (overflow_.size() >= (1u << 24))
          throw InputError("nearest line grid: too many cells, make them larger");
        word |= static_cast<std::uint32_t>(overflow_.size());
        overflow_.insert(overflow_.end(), candidates.begin(), candidates.end());
      }
      cells_.push_back(word);
    }
  }
  for (const LineElement& e : model.elements()) {
    const auto* segment = std::get_if<Segment>(&e.shape);
    const auto* arc = std::get_if<Arc>(&e.shape);
    if (segment) {
      shapes_.push_back({Shape::kSegment, segment->a, segment->b, 0.0});
    } else if (arc && arc->sweep_rad >= 2.0 * M_PI) {
      shapes_.push_back({Shape::kCircle, arc->center, Eigen::Vector2d::Zero(), arc->radius_m});
    } else {
      shapes_.push_back({Shape::kOther, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), 0.0});
    }
  }
}

Eigen::Vector2d NearestLineGrid::nearestCenterlinePoint(const Eigen::Vector2d& p) const {
  if (const std::optional<Eigen::Vector2d> q = nearestOnGrid(p)) return *q;
  return model_.nearestCenterlinePoint(p);
}

}  // namespace omnipitch

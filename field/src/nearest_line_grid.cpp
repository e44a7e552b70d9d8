#include "omnipitch/field/nearest_line_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace omnipitch {

NearestLineGrid::NearestLineGrid(const FieldModel& model, double cell_m, double margin_m)
    : model_(model), cell_m_(cell_m) {
  if (!(cell_m > 0) || !(margin_m >= 0))
    throw std::invalid_argument("nearest line grid: cell " + std::to_string(cell_m) +
                                " m, margin " + std::to_string(margin_m) +
                                " m: expected a cell > 0 and a margin >= 0");
  if (model.elements().size() > 255)
    throw std::invalid_argument("nearest line grid: more than 255 field elements");
  const FieldSpec& f = model.spec();
  const Eigen::Vector2d half(f.length_m / 2 + f.border_m + margin_m,
                             f.width_m / 2 + f.border_m + margin_m);
  origin_ = -half;
  nx_ = static_cast<int>(std::ceil(2 * half.x() / cell_m));
  ny_ = static_cast<int>(std::ceil(2 * half.y() / cell_m));
  const double diagonal = std::sqrt(2.0) * cell_m;
  const std::size_t n = model.elements().size();
  std::vector<double> d(n);
  first_.reserve(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) + 1);
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) {
      const Eigen::Vector2d c = origin_ + cell_m * Eigen::Vector2d(ix + 0.5, iy + 0.5);
      for (std::size_t e = 0; e < n; ++e) d[e] = distanceToCenterline(model.elements()[e], c);
      const double limit = *std::min_element(d.begin(), d.end()) + diagonal;
      first_.push_back(static_cast<std::uint32_t>(elements_.size()));
      for (std::size_t e = 0; e < n; ++e) {
        if (d[e] <= limit) elements_.push_back(static_cast<std::uint8_t>(e));
      }
    }
  }
  first_.push_back(static_cast<std::uint32_t>(elements_.size()));
}

Eigen::Vector2d NearestLineGrid::nearestCenterlinePoint(const Eigen::Vector2d& p) const {
  if (!covers(p)) return model_.nearestCenterlinePoint(p);
  const Eigen::Vector2d g = (p - origin_) / cell_m_;
  const std::size_t cell =
      static_cast<std::size_t>(static_cast<int>(g.y())) * static_cast<std::size_t>(nx_) +
      static_cast<std::size_t>(static_cast<int>(g.x()));
  Eigen::Vector2d best = p;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::uint32_t k = first_[cell]; k < first_[cell + 1]; ++k) {
    const Eigen::Vector2d q = closestCenterlinePoint(model_.elements()[elements_[k]], p);
    const double d2 = (q - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = q;
    }
  }
  return best;
}

}  // namespace omnipitch

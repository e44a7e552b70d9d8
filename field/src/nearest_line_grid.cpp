#include "omnipitch/field/nearest_line_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <variant>

namespace omnipitch {
namespace {

constexpr std::size_t kInline = 3;  // element indices a cell's word holds itself

}  // namespace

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
          throw std::invalid_argument("nearest line grid: too many cells, make them larger");
        word |= static_cast<std::uint32_t>(overflow_.size());
        overflow_.insert(overflow_.end(), candidates.begin(), candidates.end());
      }
      cells_.push_back(word);
    }
  }
  for (const LineElement& e : model.elements()) {
    const auto* segment = std::get_if<Segment>(&e.shape);
    shapes_.push_back(segment ? Shape{true, segment->a, segment->b} : Shape{false, {}, {}});
  }
}

Eigen::Vector2d NearestLineGrid::nearestCenterlinePoint(const Eigen::Vector2d& p) const {
  if (const std::optional<Eigen::Vector2d> q = nearestOnGrid(p)) return *q;
  return model_.nearestCenterlinePoint(p);
}

std::optional<Eigen::Vector2d> NearestLineGrid::nearestOnGrid(const Eigen::Vector2d& p) const {
  const std::ptrdiff_t cell = cellOf(p);
  if (cell < 0) return std::nullopt;
  const std::uint32_t word = cells_[static_cast<std::size_t>(cell)];
  const std::uint32_t count = word >> 24;
  const std::uint8_t* more = count > kInline ? &overflow_[word & 0xffffffu] : nullptr;
  Eigen::Vector2d best = p;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::uint32_t e = more ? more[k] : (word >> (8 * k)) & 0xffu;
    const Shape& shape = shapes_[e];
    const Eigen::Vector2d q = shape.segment ? closestOnSegment(shape.a, shape.b, p)
                                            : closestCenterlinePoint(model_.elements()[e], p);
    const double d2 = (q - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = q;
    }
  }
  return best;
}

}  // namespace omnipitch
